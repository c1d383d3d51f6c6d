// Seeded, platform-independent random numbers.
//
// std::mt19937_64's output sequence is fixed by the standard, but the
// std::*_distribution algorithms are not, so the same seed could give other
// numbers on another standard library. Everything seeded in usvtune draws
// through these helpers instead: same seed, same numbers, everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace usvtune {

// The seed of stream `index` of a campaign seeded by `seed` (SplitMix64
// finalizers over both): draw i of a Monte Carlo campaign depends on
// (seed, i) alone, so it is the same for any campaign size, thread count or
// shard (equations.md §17).
inline std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t index) {
  const auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(seed + 0x9e3779b97f4a7c15ULL * (mix(index + 0x9e3779b97f4a7c15ULL) | 1));
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform on [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Standard normal by Box–Muller; the second value of each pair is kept
  // for the next call.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace usvtune
