// CostAccumulator (core/sim/cost.h) for a BatchSimulator: the same sums of
// equations.md §11 (E, effort, rate) per lane, term by term in the same
// order, so each lane's figures are the scalar accumulator's. A lane stops
// summing at the sample where its run stops (BatchSample::active), as the
// scalar run stops calling its sink.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/sim/batch_simulator.h"
#include "core/sim/cost.h"
#include "core/sim/lanes.h"

namespace usvtune {

template <int K>
class BatchCostAccumulator {
 public:
  using L = Lanes<K>;

  // scale[l]: EffortScale of lane l's scenario (spare lanes: anything finite).
  BatchCostAccumulator(const CostOptions& options, double Ts, long steps,
                       const std::array<Eigen::Vector3d, K>& scale)
      : criterion_(options.criterion), Ts_(Ts), K_(steps) {
    for (int i = 0; i < 3; ++i) {
      Q_[i] = options.Q[i];
      R_[i] = options.R[i];
      // As Eigen's cwiseInverse: 1 / s per lane.
      for (int l = 0; l < K; ++l) inv_scale_[i].set(l, 1.0 / scale[l][i]);
    }
  }

  void operator()(const BatchSample<K>& s) {
    if (s.k >= K_) return;  // integrals over k = 0 … K−1 (equations.md §11)
    const L t = s.t;
    const LaneMask<K> on = s.active;
    for (int i = 0; i < 3; ++i) {
      const L e = s.r[i] - s.x[i];
      L term;
      switch (criterion_) {
        case ErrorCriterion::kIse:
          term = Q_[i] * e * e;
          break;
        case ErrorCriterion::kIae:
          term = Q_[i] * abs(e);
          break;
        case ErrorCriterion::kItae:
          term = Q_[i] * t * abs(e);
          break;
      }
      error_ = Select(on, error_ + term, error_);
      const L tau = s.tau_b[i] * inv_scale_[i];
      effort_ = Select(on, effort_ + R_[i] * tau * tau, effort_);
      if (s.k > 0) {
        const L d = tau - tau_prev_[i];
        rate_ = Select(on, rate_ + R_[i] * d * d, rate_);
      }
      tau_prev_[i] = tau;
    }
  }

  double error(int lane) const { return Ts_ * error_[lane]; }
  double effort(int lane) const { return Ts_ * effort_[lane]; }
  double rate(int lane) const { return rate_[lane] / Ts_; }

 private:
  ErrorCriterion criterion_;
  L Q_[3], R_[3], inv_scale_[3];
  double Ts_;
  long K_;
  L error_{0.0}, effort_{0.0}, rate_{0.0};
  L tau_prev_[3] = {L(0.0), L(0.0), L(0.0)};
};

}  // namespace usvtune
