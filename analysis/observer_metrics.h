// The observer-benchmark metrics that the run summary (core/sim/run_metrics.h:
// RMS and IAE of e, max |e| over the steady window, effort) does not hold,
// as pure functions on sampled signals of one channel. Samples are
// x_k = x(t_k), t_k = k Ts, k = 0 … K.
//
//   RateRms             RMS(Δτ/Ts) = sqrt( (1/K) Σ_{k=1}^{K} ((τ_k − τ_{k−1}) / Ts)² )
//                       (measurement noise shows up here as chatter)
//   RmsDifferenceFrom   sqrt( mean over t_k ≥ t0 of (a_k − b_k)² ), used for the
//                       disturbance-estimation error f̂ − f on the steady window
//   NoiseGain           std over t_k ≥ t0 of (p̂_k − p_k), divided by σ: how much of
//                       the measurement noise the position estimate passes on (1 would
//                       be the raw measurement); NaN when σ = 0 (no noise: undefined).
//                       The std is of the whole estimation error, so a periodic error
//                       that the disturbance leaves in p̂ counts too: it bounds the
//                       pure noise gain from above and equals it when that error is
//                       small against σ
//   PeakAbsUntil        max |x_k| over t_k ≤ t1 (observer peaking in τ over the first
//                       second)
//
// A window that holds no sample gives NaN. The steady-window test
// t_k ≥ t0 − 1e-9 Ts is MetricsAccumulator's, so that both count the same
// samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace usvtune {

inline bool InSteadyWindow(double t, double t0, double Ts) { return t >= t0 - 1e-9 * Ts; }

inline double RateRms(std::span<const double> tau, double Ts) {
  if (tau.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t k = 1; k < tau.size(); ++k) {
    const double rate = (tau[k] - tau[k - 1]) / Ts;
    sum += rate * rate;
  }
  return std::sqrt(sum / static_cast<double>(tau.size() - 1));
}

inline double RmsDifferenceFrom(std::span<const double> a, std::span<const double> b,
                                std::span<const double> t, double t0, double Ts) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!InSteadyWindow(t[k], t0, Ts)) continue;
    const double d = a[k] - b[k];
    sum += d * d;
    ++n;
  }
  return n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
}

// Population std (divide by n): the window has thousands of samples, and
// the mean is removed so that a steady bias is not counted as noise.
inline double NoiseGain(std::span<const double> p_hat, std::span<const double> p,
                        std::span<const double> t, double t0, double Ts, double sigma) {
  if (!(sigma > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (InSteadyWindow(t[k], t0, Ts)) {
      mean += p_hat[k] - p[k];
      ++n;
    }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  mean /= n;
  double var = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (InSteadyWindow(t[k], t0, Ts)) {
      const double d = p_hat[k] - p[k] - mean;
      var += d * d;
    }
  return std::sqrt(var / n) / sigma;
}

inline double PeakAbsUntil(std::span<const double> x, std::span<const double> t, double t1,
                           double Ts) {
  double peak = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < t.size() && t[k] <= t1 + 1e-9 * Ts; ++k)
    peak = std::isnan(peak) ? std::abs(x[k]) : std::max(peak, std::abs(x[k]));
  return peak;
}

}  // namespace usvtune
