// The initializer of equations.md §13: equation-error linear least squares. With
// ν and ν̇ from Savitzky–Golay smoothed derivatives of the log, the model
// M ν̇ + C(ν)ν + D(ν)ν = τ + b (equations.md §2) is linear in θ and b:
//
//   X: m11 u̇ − m22 v r + Xu u + Xuu |u|u       = τx + bx
//   Y: m22 v̇ + m11 u r + Yv v + Yvv |v|v       = τy + by
//   N: m33 ṙ + (m22 − m11) u v + Nr r + Nrr |r|r = τn + bn
//
// With the automatic window (the default) each DOF whose velocity is
// measured has its rows filtered with its derivative's own kernel, so that
// τ and ν̇ are smoothed alike ((13.0b) of equations.md §13.2).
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
  // Savitzky–Golay window length [s], one for every channel and for the
  // derivatives, with the regression (13.1) on the unfiltered τ. Without a
  // value (the default) the states keep a kStateWindow_s window, and each
  // measured velocity's derivative gets the window its noise asks for
  // (ChooseSavitzkyGolayWindow) with its DOF's rows of (13.1) filtered
  // consistently (equations.md §13.2).
  std::optional<double> window_s;
  int order = 3;  // polynomial degree
};

// The states' window without a window_s [s]: long enough that the second
// derivative of a noisy pose (positions-only logs) is usable: at 1 s the
// shipped 20 Hz experiment starts in the wrong basin, from 2 s on it
// converges. The states start the shooting segments (§13.3).
inline constexpr double kStateWindow_s = 3.0;
// The shortest automatic half window [samples]: 5 samples, the fewest a
// cubic fits with a residual (order < 2m + 1); raised to fit a higher order.
inline constexpr int kMinAutoHalfWindow = 2;
// The longest automatic window, as a fraction of the log's samples.
inline constexpr double kMaxAutoWindowFraction = 0.1;
// ρ of ChooseSavitzkyGolayWindow: the derivative's noise variance at most
// 5 % of its signal's, so errors in the regressors bias a mass low by ≲ 5 %.
inline constexpr double kMaxDerivativeNoiseRatio = 0.05;

// Smoothed state estimates of a log and their time derivative, per sample:
// measured channels smoothed; ν derived from the smoothed η̇ (ν = J(ψ)ᵀ η̇)
// where it was not measured; ψ from the course and the drift angle when
// only x, y and u, v are logged; unmeasured x, y left at zero.
struct SmoothedLog {
  std::vector<Vec6d> x;      // [η; ν]
  std::vector<Vec6d> x_dot;  // [η̇; ν̇]
  // Per channel: the half window m of its derivative [samples] (0 when
  // the channel is neither measured nor derived), and the white-noise
  // std of a measured channel estimated from its third differences
  // (DifferenceNoiseStd; 0 when unmeasured).
  std::array<int, kIdentChannels> half_window{};
  std::array<double, kIdentChannels> noise_std{};
  // Per DOF (surge, sway, yaw): its velocity measured and its derivative
  // from the automatic window, so that its rows of (13.1) are filtered
  // with the same window (EquationErrorEstimate).
  std::array<bool, 3> filtered{};
  // The kernel G_j, j = −m … m − 1, of a filtered DOF: its ν̇ is
  // Σ_j G_j (ν_{k+j+1} − ν_{k+j}) / Ts (the derivative weights summed by
  // parts, Σ_j G_j = 1), and the rest of its row is filtered with G.
  std::array<std::vector<double>, 3> kernel;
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
