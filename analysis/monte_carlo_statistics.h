// Statistics of a Monte Carlo campaign (equations.md §17): a proportion
// with its Wilson interval, and percentiles by linear interpolation between
// order statistics (Hyndman–Fan type 7, NumPy's default).
#pragma once

#include <span>

namespace usvtune {

struct Proportion {
  long successes = 0, trials = 0;
  double estimate = 0.0;            // successes / trials
  double lower = 0.0, upper = 1.0;  // the Wilson interval, eq. (17.1)
};

// z = 1.959964 gives the 95 % interval. Throws std::invalid_argument unless
// 0 ≤ successes ≤ trials and trials ≥ 1.
Proportion WilsonInterval(long successes, long trials, double z = 1.959963984540054);

// The q-quantile, q ∈ [0, 1], of `sorted` (ascending, non-empty). Throws
// std::invalid_argument otherwise.
double Percentile(std::span<const double> sorted, double q);

}  // namespace usvtune
