// A shooting segment (optimizers/identification/shooting_residual.h) as a
// Ceres cost function with the analytic Jacobian of forward sensitivities
// (shooting_sensitivity.h, equations.md §13.3), in place of autodiff.
#pragma once

#include <ceres/cost_function.h>

#include <cstdint>
#include <vector>

#include "optimizers/identification/shooting_residual.h"

namespace usvtune {

// Parameter blocks q (9), [b (3)], [log g (3)], s_j (6), [s_j+1 (6)], as
// ShootingResidual.
template <bool kBias, bool kNext, bool kGain = false>
class ShootingCost final : public ceres::CostFunction {
 public:
  explicit ShootingCost(const ShootingSegment& seg) : residual_(seg) {
    set_num_residuals(seg.num_residuals());
    std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
    sizes->push_back(HullParams::kSize);
    if (kBias) sizes->push_back(3);
    if (kGain) sizes->push_back(3);
    sizes->push_back(6);
    if (kNext) sizes->push_back(6);
  }

  bool Evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    return residual_.EvaluateWithJacobians(parameters, residuals, jacobians);
  }

 private:
  ShootingResidual<kBias, kNext, kGain> residual_;
};

// The cost function of `seg`, with or without a bias block and a gain block.
inline ceres::CostFunction* MakeShootingCost(const ShootingSegment& seg, bool bias,
                                             bool gain = false) {
  if (gain) {
    if (bias && seg.has_next) return new ShootingCost<true, true, true>(seg);
    if (bias) return new ShootingCost<true, false, true>(seg);
    if (seg.has_next) return new ShootingCost<false, true, true>(seg);
    return new ShootingCost<false, false, true>(seg);
  }
  if (bias && seg.has_next) return new ShootingCost<true, true>(seg);
  if (bias) return new ShootingCost<true, false>(seg);
  if (seg.has_next) return new ShootingCost<false, true>(seg);
  return new ShootingCost<false, false>(seg);
}

}  // namespace usvtune
