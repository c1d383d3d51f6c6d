// The shared noise draws (core/sim/noise_draws.h) are Rng(seed).Normal()'s
// sequence itself: compared exactly, since they must be the numbers the
// scalar Simulator draws (a batched lane adds σ times them to η as
// Simulator::Measure adds σ times its draws).
#include "core/sim/noise_draws.h"

#include <gtest/gtest.h>

#include "core/model/random.h"

namespace usvtune {
namespace {

TEST(NoiseDraws, AreTheRngSequence) {
  ClearNoiseDrawCache();
  for (std::uint64_t seed : {1u, 2u, 12345u}) {
    const auto draws = SharedNoiseDraws(seed, 3001);
    ASSERT_EQ(draws->size(), 3001u);
    Rng rng(seed);
    for (std::size_t i = 0; i < draws->size(); ++i)
      ASSERT_EQ((*draws)[i], rng.Normal()) << "seed " << seed << ", draw " << i;
  }
}

TEST(NoiseDraws, SharedAndServedFromLongerSequences) {
  ClearNoiseDrawCache();
  const auto long_run = SharedNoiseDraws(7, 300);
  EXPECT_EQ(SharedNoiseDraws(7, 300), long_run);  // the same object, not redrawn
  EXPECT_EQ(SharedNoiseDraws(7, 100), long_run);  // a prefix of the same numbers
  const auto other = SharedNoiseDraws(8, 300);
  EXPECT_NE(other, long_run);
  EXPECT_NE((*other)[0], (*long_run)[0]);
  // A longer request than the cached one is drawn anew and starts the same.
  const auto longer = SharedNoiseDraws(7, 600);
  ASSERT_EQ(longer->size(), 600u);
  for (int i = 0; i < 300; ++i) EXPECT_EQ((*longer)[i], (*long_run)[i]);
}

TEST(NoiseDraws, CacheIsBounded) {
  ClearNoiseDrawCache();
  const auto first = SharedNoiseDraws(1000, 30);
  for (std::uint64_t s = 0; s < kMaxNoiseCacheEntries; ++s) SharedNoiseDraws(2000 + s, 30);
  // Seed 1000 was evicted: a new object with the same numbers.
  const auto again = SharedNoiseDraws(1000, 30);
  EXPECT_NE(again, first);
  EXPECT_EQ(*again, *first);
}

}  // namespace
}  // namespace usvtune
