// Per-channel summary metrics of a run (the `simulate --summary` figures):
// RMS error, the paper's "periodic tracking error" max |e| over a steady
// window, IAE and control effort. e = r − η per channel (x, y, ψ).
// Integrals follow equations.md §11: ∫ g dt ≈ Ts Σ_{k=0}^{K−1} g_k.
//
// A run that left the bounds (status.stable false) stopped before the end
// of its steady window, so its max_steady_error is undefined: NaN, not the
// 0 of an empty max; the other figures cover the samples up to the failure.
// An open-loop run tracks nothing; its summary is the excitation (tau_rms,
// effort) and the range of each state x, y, ψ, u, v, r.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sim/simulator.h"

namespace usvtune {

struct ChannelMetrics {
  double rms_error = 0.0;         // over the whole run [m or rad]
  double max_steady_error = 0.0;  // max |e| for t ≥ steady_start; NaN if unstable
  double iae = 0.0;               // ∫ |e| dt
  double effort = 0.0;            // ∫ τ² dt [N² s or (N m)² s]
  double tau_rms = 0.0;           // RMS of τ [N or N m]
};

struct RunSummary {
  RunStatus status;
  double steady_start = 0.0;  // [s]
  std::array<ChannelMetrics, 3> channel;
  // min and max over the samples of x, y, ψ, u, v, r [m, m, rad, m/s, m/s, rad/s].
  std::array<double, 6> state_min{}, state_max{};
};

// A sink for Simulator::Run that accumulates RunSummary without storing
// the trajectory.
class MetricsAccumulator {
 public:
  MetricsAccumulator(double Ts, long K, double steady_start)
      : Ts_(Ts), K_(K), steady_start_(steady_start) {}

  void operator()(const StepSample& s) {
    ++count_;
    for (int i = 0; i < 3; ++i) {
      const double e = s.ref.r[i] - s.x[i];
      sum_e2_[i] += e * e;
      sum_tau2_all_[i] += s.tau_b[i] * s.tau_b[i];
      if (s.k < K_) {
        iae_[i] += std::abs(e) * Ts_;
        effort_[i] += s.tau_b[i] * s.tau_b[i] * Ts_;
      }
      if (s.t >= steady_start_ - 1e-9 * Ts_) max_e_[i] = std::max(max_e_[i], std::abs(e));
    }
    x_min_ = x_min_.cwiseMin(s.x);
    x_max_ = x_max_.cwiseMax(s.x);
  }

  RunSummary Finish(const RunStatus& status) const {
    RunSummary out;
    out.status = status;
    out.steady_start = steady_start_;
    for (int i = 0; i < 3; ++i) {
      ChannelMetrics& m = out.channel[i];
      m.rms_error = count_ ? std::sqrt(sum_e2_[i] / count_) : 0.0;
      m.max_steady_error =
          status.stable && count_ > 0 ? max_e_[i] : std::numeric_limits<double>::quiet_NaN();
      m.iae = iae_[i];
      m.effort = effort_[i];
      m.tau_rms = count_ ? std::sqrt(sum_tau2_all_[i] / count_) : 0.0;
    }
    for (int j = 0; j < 6; ++j) {
      out.state_min[j] = count_ ? x_min_[j] : std::numeric_limits<double>::quiet_NaN();
      out.state_max[j] = count_ ? x_max_[j] : std::numeric_limits<double>::quiet_NaN();
    }
    return out;
  }

 private:
  double Ts_;
  long K_;
  double steady_start_;
  long count_ = 0;
  Eigen::Vector3d sum_e2_ = Eigen::Vector3d::Zero(), sum_tau2_all_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d iae_ = Eigen::Vector3d::Zero(), effort_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_e_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> x_min_ =
      Eigen::Matrix<double, 6, 1>::Constant(std::numeric_limits<double>::infinity());
  Eigen::Matrix<double, 6, 1> x_max_ = -x_min_;
};

// Convenience: run and summarize; the steady window defaults to the
// second half of the horizon.
inline RunSummary Summarize(const Simulator& sim, double steady_start) {
  const SimOptions& o = sim.scenario().sim;
  MetricsAccumulator acc(o.Ts, o.steps(), steady_start);
  const RunStatus st = sim.Run(acc);
  return acc.Finish(st);
}

}  // namespace usvtune
