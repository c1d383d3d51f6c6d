// The initializer of equations.md §13: equation-error linear least squares. With
// ν and ν̇ from Savitzky–Golay smoothed derivatives of the log, the model
// M ν̇ + C(ν)ν + D(ν)ν = τ + b (equations.md §2) is linear in θ and b:
//
//   X: m11 u̇ − m22 v r + Xu u + Xuu |u|u       = τx + bx
//   Y: m22 v̇ + m11 u r + Yv v + Yvv |v|v       = τy + by
//   N: m33 ṙ + (m22 − m11) u v + Nr r + Nrr |r|r = τn + bn
//
// Differentiating noisy data biases this estimate (errors in the
// regressors), so it is only the starting point of the output-error fit.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "core/model/vessel_model.h"
#include "optimizers/identification/identification_data.h"

namespace usvtune {

struct SmoothingOptions {
  // Savitzky–Golay window length [s]. Long enough that the second
  // derivative of a noisy pose (positions-only logs) is usable: at 1 s the
  // shipped 20 Hz experiment starts in the wrong basin, from 2 s on it
  // converges to the same optimum.
  double window_s = 3.0;
  int order = 3;  // polynomial degree
};

// Smoothed state estimates of a log and their time derivative, per sample:
// measured channels smoothed; ν derived from the smoothed η̇ (ν = J(ψ)ᵀ η̇)
// where it was not measured; ψ from the course and the drift angle when
// only x, y and u, v are logged; unmeasured x, y left at zero.
struct SmoothedLog {
  std::vector<Vec6d> x;      // [η; ν]
  std::vector<Vec6d> x_dot;  // [η̇; ν̇]
};
SmoothedLog SmoothLog(const IdentificationLog& log, const SmoothingOptions& options);

struct EquationErrorResult {
  // Non-positive values replaced, and the time-constant floor applied
  // (see .cc).
  HullParams theta;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // only when estimated
  std::array<double, HullParams::kSize> raw{};     // the least-squares solution itself
  // Per DOF (surge, sway, yaw): the mass raised (or, with the mass fixed,
  // the damping lowered) to meet the time-constant floor.
  std::array<bool, 3> floored{};
};

// The shortest time constant m_i / (D_i + 2 D_ii |ν_i|max) a start may have, in
// sample intervals (equations.md §13.2). Errors in the regressors bias the
// masses low (a smoothed ν̇ is attenuated where τ switches), and a start
// faster than the sampling cannot be integrated at the log's step.
inline constexpr double kMinTimeConstantSamples = 4.0;

// Least squares over the samples of `logs` in [0, end[i]) of each log.
// `fixed[i]` holds a parameter at its value; `estimate_bias` adds b. The
// time-constant floor is kMinTimeConstantSamples of the longest mean
// sampling period of the logs, at the largest smoothed speeds.
EquationErrorResult EquationErrorEstimate(
    const std::vector<IdentificationLog>& logs, const std::vector<SmoothedLog>& smoothed,
    const std::vector<std::size_t>& end,
    const std::array<std::optional<double>, HullParams::kSize>& fixed, bool estimate_bias);

}  // namespace usvtune
