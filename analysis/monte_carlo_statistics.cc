#include "analysis/monte_carlo_statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace usvtune {

Proportion WilsonInterval(long successes, long trials, double z) {
  if (trials < 1 || successes < 0 || successes > trials || !(z > 0))
    throw std::invalid_argument("WilsonInterval: " + std::to_string(successes) + " of " +
                                std::to_string(trials));
  const double n = double(trials), p = double(successes) / n, z2 = z * z;
  const double centre = p + z2 / (2 * n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  const double denom = 1 + z2 / n;
  Proportion out;
  out.successes = successes;
  out.trials = trials;
  out.estimate = p;
  // At p = 0 or 1 the bound is exactly 0 or 1 in exact arithmetic.
  out.lower = successes == 0 ? 0.0 : std::max(0.0, (centre - half) / denom);
  out.upper = successes == trials ? 1.0 : std::min(1.0, (centre + half) / denom);
  return out;
}

double Percentile(std::span<const double> sorted, double q) {
  if (sorted.empty() || !(q >= 0 && q <= 1))
    throw std::invalid_argument("Percentile: q = " + std::to_string(q) + " of " +
                                std::to_string(sorted.size()) + " values");
  // equations.md §17's h − 1: the 0-based position of the quantile.
  const double h = (double(sorted.size()) - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - double(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace usvtune
