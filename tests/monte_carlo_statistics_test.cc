// Campaign statistics (analysis/monte_carlo_statistics.h, equations.md
// §17): the Wilson interval's closed forms at the edges, its symmetry and
// its coverage, and type-7 percentiles.
#include "analysis/monte_carlo_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace usvtune {
namespace {

constexpr double kZ = 1.959963984540054;

TEST(WilsonInterval, AtZeroSuccessesTheUpperBoundIsZSquaredOverNPlusZSquared) {
  for (const long n : {1L, 10L, 1000L}) {
    const Proportion p = WilsonInterval(0, n);
    EXPECT_EQ(p.lower, 0.0);
    EXPECT_NEAR(p.upper, kZ * kZ / (n + kZ * kZ), 1e-15);
    const Proportion all = WilsonInterval(n, n);
    EXPECT_EQ(all.upper, 1.0);
    EXPECT_NEAR(all.lower, n / (n + kZ * kZ), 1e-15);
  }
}

TEST(WilsonInterval, IsSymmetricUnderSwappingSuccessesAndFailures) {
  for (long s = 0; s <= 37; ++s) {
    const Proportion a = WilsonInterval(s, 37), b = WilsonInterval(37 - s, 37);
    EXPECT_NEAR(a.lower, 1 - b.upper, 1e-14);
    EXPECT_NEAR(a.upper, 1 - b.lower, 1e-14);
    EXPECT_LE(a.lower, a.estimate);
    EXPECT_GE(a.upper, a.estimate);
  }
}

// Exact coverage under the binomial law: Wilson's 95 % interval holds p
// with probability close to 95 % (within 2 % here) even for small n, where
// the normal-approximation interval falls far short.
TEST(WilsonInterval, CoversTheTrueProportionAboutNinetyFivePercentOfTheTime) {
  for (const double p : {0.1, 0.3, 0.5}) {
    constexpr long n = 60;
    double coverage = 0, pmf = std::pow(1 - p, n);
    for (long s = 0; s <= n; ++s) {
      const Proportion w = WilsonInterval(s, n);
      if (w.lower <= p && p <= w.upper) coverage += pmf;
      pmf *= double(n - s) / double(s + 1) * p / (1 - p);
    }
    EXPECT_NEAR(coverage, 0.95, 0.02) << "p = " << p;
  }
}

TEST(WilsonInterval, RejectsImpossibleCounts) {
  EXPECT_THROW(WilsonInterval(0, 0), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(5, 4), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(-1, 4), std::invalid_argument);
}

TEST(Percentile, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(Percentile(x, 0.0), 1);
  EXPECT_DOUBLE_EQ(Percentile(x, 1.0), 4);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.95), 3.85);  // h = 3·0.95 = 2.85 past x(1)
  const std::vector<double> one = {7};
  EXPECT_DOUBLE_EQ(Percentile(one, 0.99), 7);
  // Of 0, 1, …, 100 the q-quantile is 100 q exactly.
  std::vector<double> ramp;
  for (int i = 0; i <= 100; ++i) ramp.push_back(i);
  for (const double q : {0.5, 0.95, 0.99}) EXPECT_NEAR(Percentile(ramp, q), 100 * q, 1e-12);
  EXPECT_THROW(Percentile(std::vector<double>{}, 0.5), std::invalid_argument);
  EXPECT_THROW(Percentile(x, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace usvtune
