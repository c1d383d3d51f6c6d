// The observer-benchmark metrics that the run summary (core/sim/run_metrics.h:
// RMS and IAE of e, max |e| over the steady window, effort) does not hold,
// on sampled signals of one channel (equations.md §10.2). Samples are
// x_k = x(t_k), t_k = k Ts, k = 0 … K.
//
//   RateRms             RMS(Δτ/Ts) = sqrt( (1/K) Σ_{k=1}^{K} ((τ_k − τ_{k−1}) / Ts)² )   (10.3)
//                       (measurement noise shows up here as chatter)
//   RmsDifferenceFrom   sqrt( mean over t_k ≥ t0 of (a_k − b_k)² ), used for the       (10.4)
//                       disturbance-estimation error f̂ − f on the steady window
//   NoiseGain           std over t_k ≥ t0 of (p̂_k − p_k), divided by σ: how much of  (10.5)
//                       the measurement noise the position estimate passes on (1 would
//                       be the raw measurement); NaN when σ = 0 (no noise: undefined).
//                       The std is of the whole estimation error, so a periodic error
//                       that the disturbance leaves in p̂ counts too: it bounds the
//                       pure noise gain from above and equals it when that error is
//                       small against σ
//   PeakAbsUntil        max |x_k| over t_k ≤ t1 (observer peaking in τ over the first  (10.6)
//                       second)
//
// Each formula is written once, as a streaming accumulator fed one sample
// at a time in k order (RateRmsAccumulator, RmsAccumulator,
// NoiseGainAccumulator, PeakAbsAccumulator); the functions on whole signals
// feed them, and so does the bench's per-run sink (analysis/observer_bench.cc),
// so a run measured on the fly and one measured from its recorded samples
// do the same sums in the same order: the same bits. The accumulators know
// no time: the caller feeds the samples of the window (InSteadyWindow,
// InStartWindow), so that a sink with three channels tests the window once
// per sample.
//
// A window that holds no sample gives NaN. The steady-window test
// t_k ≥ t0 − 1e-9 Ts is MetricsAccumulator's, so that both count the same
// samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

namespace usvtune {

inline bool InSteadyWindow(double t, double t0, double Ts) { return t >= t0 - 1e-9 * Ts; }

// PeakAbsUntil's window t_k ≤ t1, with the same 1e-9 Ts slack for a t_k
// that rounded past t1. The times increase, so the window ends at the first
// sample outside it.
inline bool InStartWindow(double t, double t1, double Ts) { return t <= t1 + 1e-9 * Ts; }

// (10.3): fed every τ_k of the run, k = 0 … K.
class RateRmsAccumulator {
 public:
  explicit RateRmsAccumulator(double Ts) : Ts_(Ts) {}

  void Add(double tau) {
    if (n_ > 0) {
      const double rate = (tau - prev_) / Ts_;
      sum_ += rate * rate;
    }
    prev_ = tau;
    ++n_;
  }

  // NaN below two samples: no difference quotient.
  double Value() const {
    return n_ < 2 ? std::numeric_limits<double>::quiet_NaN()
                  : std::sqrt(sum_ / static_cast<double>(n_ - 1));
  }

 private:
  double Ts_;
  double prev_ = 0.0, sum_ = 0.0;
  long n_ = 0;
};

// sqrt(mean d_k²) of the d_k fed; (10.4) with d_k = f̂_k − f_k of the
// steady window.
class RmsAccumulator {
 public:
  void Add(double d) {
    sum_ += d * d;
    ++n_;
  }

  double Value() const {
    return n_ ? std::sqrt(sum_ / static_cast<double>(n_))
              : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  double sum_ = 0.0;
  long n_ = 0;
};

// (10.5): fed d_k = p̂_k − p_k of the steady window. The population std
// (divide by n) about the mean: the window has thousands of samples, and
// the mean is removed so that a steady bias is not counted as noise. Two
// passes (mean, then the squares about it) rather than a one-pass update,
// whose rounding differs, so the d_k are kept: `capacity` (the most samples
// the window can hold) is reserved up front, so that Add does not allocate.
// Nothing is kept when σ ≤ 0, whose gain is NaN anyway.
class NoiseGainAccumulator {
 public:
  NoiseGainAccumulator(double sigma, std::size_t capacity) : sigma_(sigma), keep_(sigma > 0.0) {
    if (keep_) d_.reserve(capacity);
  }

  void Add(double d) {
    if (keep_) d_.push_back(d);
  }

  double Value() const {
    if (!keep_ || d_.empty()) return std::numeric_limits<double>::quiet_NaN();
    double mean = 0.0;
    for (double e : d_) mean += e;
    const long n = static_cast<long>(d_.size());
    mean /= static_cast<double>(n);
    double var = 0.0;
    for (double e : d_) {
      const double c = e - mean;
      var += c * c;
    }
    return std::sqrt(var / static_cast<double>(n)) / sigma_;
  }

 private:
  double sigma_;
  bool keep_;
  std::vector<double> d_;
};

// (10.6): max |x_k| of the x_k fed (those of InStartWindow).
class PeakAbsAccumulator {
 public:
  void Add(double x) { peak_ = std::isnan(peak_) ? std::abs(x) : std::max(peak_, std::abs(x)); }
  double Value() const { return peak_; }

 private:
  double peak_ = std::numeric_limits<double>::quiet_NaN();
};

inline double RateRms(std::span<const double> tau, double Ts) {
  RateRmsAccumulator acc(Ts);
  for (double x : tau) acc.Add(x);
  return acc.Value();
}

inline double RmsDifferenceFrom(std::span<const double> a, std::span<const double> b,
                                std::span<const double> t, double t0, double Ts) {
  RmsAccumulator acc;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (InSteadyWindow(t[k], t0, Ts)) acc.Add(a[k] - b[k]);
  return acc.Value();
}

inline double NoiseGain(std::span<const double> p_hat, std::span<const double> p,
                        std::span<const double> t, double t0, double Ts, double sigma) {
  NoiseGainAccumulator acc(sigma, t.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    if (InSteadyWindow(t[k], t0, Ts)) acc.Add(p_hat[k] - p[k]);
  return acc.Value();
}

inline double PeakAbsUntil(std::span<const double> x, std::span<const double> t, double t1,
                           double Ts) {
  PeakAbsAccumulator acc;
  for (std::size_t k = 0; k < t.size() && InStartWindow(t[k], t1, Ts); ++k) acc.Add(x[k]);
  return acc.Value();
}

}  // namespace usvtune
