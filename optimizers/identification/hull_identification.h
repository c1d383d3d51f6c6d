// The hull identification problem (equations.md §13), without its solver:
// the options of a fit, its result, and how a log is cut into estimation
// part, segments and hold-out. Eigen only, so that the readers and writers
// of these (io/identification) do not link Ceres; the Ceres solver is
// optimizers/identification/solver/hull_identifier.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model/vessel_model.h"
#include "optimizers/identification/equation_error.h"
#include "optimizers/identification/identification_data.h"
#include "optimizers/identification/input_gain.h"
#include "optimizers/identification/shooting_residual.h"

namespace usvtune {

struct HullIdentifierOptions {
  double segment_length_s = 5.0;  // multiple-shooting segment [s]
  // Last part of each log kept for validation, [0, 0.9]; a positive
  // fraction keeps at least one sample.
  double holdout_fraction = 0.2;
  int substeps = 1;  // RK4 steps per sample interval
  // A value holds that parameter fixed; θ index order of HullParams::kNames.
  // Masses > 0, damping ≥ 0 (0: the hull has no such term).
  std::array<std::optional<double>, HullParams::kSize> fixed;
  // Box bounds of the fit per coefficient (equations.md §13.3). Without a
  // value: damping ≥ 0 and a mass unbounded (its log is fitted); no upper
  // bound. A free parameter that ends on a bound is reported `at bound`.
  std::array<std::optional<double>, HullParams::kSize> lower, upper;
  // A value replaces the equation-error start for that parameter.
  std::array<std::optional<double>, HullParams::kSize> initial;
  bool estimate_bias = false;  // a constant force bias per DOF [N, N, N m]
  // The per-DOF input gain g (τ → g ∘ τ + b; input_gain.h, equations.md
  // §13.8); without directions g = 1 and nothing is added to the fit.
  InputGainOptions input_gain;
  // Channels to fit ([x, y, ψ, u, v, r]); a channel must also be in the log.
  std::array<bool, kIdentChannels> use{true, true, true, true, true, true};
  // Given noise std per channel [m, m, rad, m/s, m/s, rad/s]; the others
  // are estimated from the residuals of a first fit.
  std::array<std::optional<double>, kIdentChannels> noise_std;
  double continuity_std_ratio = 0.1;  // σ_cont / σ (equations.md §13 default: a tenth)
  IdentLoss loss = IdentLoss::kNone;
  double loss_scale = 3.0;   // δ of the robust loss [σ]
  int max_iterations = 100;  // per fit
  int threads = 2;
  double function_tolerance = 1e-10, parameter_tolerance = 1e-10, gradient_tolerance = 1e-12;
  SmoothingOptions smoothing;
  double warn_relative_std = 0.5;  // warn above this std/θ
  double warn_correlation = 0.95;  // warn above this |correlation|

  // The message starts with the field's name as spelled here ("holdout_fraction:
  // …", "fixed.m11: …"), so that a reader can name its own key instead.
  bool IsValid(std::string* error) const;
  // The fewest samples a log needs at sampling period Ts: one whole segment
  // in the estimation part, plus the hold-out. In closed form (O(1) for any
  // segment length and Ts); SIZE_MAX when no log could be that long.
  std::size_t MinimumSamples(double Ts) const;
};

struct HullIdentificationSummary {
  enum class Status { kConverged, kNoConvergence, kFailure };
  Status status = Status::kFailure;
  std::string termination;  // Ceres' termination type of the final fit
  std::string message;      // Ceres' message
  int iterations = 0;       // over all fits
  // Fits run: up to two coarse ones (the second from the equation-error
  // start when `initial` is given, equations.md §13.3), then the final one,
  // or two when σ is estimated and no coarse fit succeeded.
  int fits = 0;
  double time_s = 0.0;  // wall time of the whole identification
  double solver_time_s = 0.0;
  double initial_cost = 0.0, final_cost = 0.0;  // of the final fit (½ Σ r²)
  int segments = 0;
  long residuals = 0, parameters = 0;
  bool covariance_ok = false;
  std::string BriefReport() const;
};

// Why a result must not be used as a hull (HullIdentificationResult::Failure).
enum class HullFitFailure {
  kNone,
  kSolver,        // Ceres failed, or θ or the cost is not finite
  kUndetermined,  // the logs do not determine some parameters (rank-deficient Jacobian)
};

struct HullIdentificationResult {
  HullParams theta;    // estimate
  HullParams initial;  // equation-error start (after `initial` overrides)
  std::array<bool, HullParams::kSize> fixed{};
  // Free parameters that ended on a bound of the fit: held there for the
  // covariance, with std 0 and the interval [θ, θ], flag "at bound".
  std::array<bool, HullParams::kSize> at_bound{};
  // The bounds in force (−inf/inf without one; damping ≥ 0 by default).
  std::array<double, HullParams::kSize> lower_bound{}, upper_bound{};
  std::array<double, HullParams::kSize> std_dev{};  // NaN when the covariance failed
  std::array<double, HullParams::kSize> lower95{}, upper95{};
  // "", "fixed", "at bound", "poorly excited", "correlated", "no covariance",
  // "undetermined", "unexcited"
  std::array<std::string, HullParams::kSize> flag;
  Eigen::Matrix<double, 9, 9> correlation = Eigen::Matrix<double, 9, 9>::Identity();
  bool has_bias = false;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero(), bias_std = Eigen::Vector3d::Zero();
  // The input gain: g per DOF (1 when not identified), the covariance of
  // log g (zero where held), and the reported parameters (a lever arm, a
  // thrust gain) with std and 95 % interval by the delta method.
  bool has_gain = false;
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();
  Eigen::Matrix3d log_gain_covariance = Eigen::Matrix3d::Zero();
  std::vector<GainEstimate> gain_estimates;
  std::array<bool, kIdentChannels> used{};         // channels fitted
  std::array<double, kIdentChannels> noise_std{};  // σ used in the final weights
  std::array<bool, kIdentChannels> noise_estimated{};
  // Every estimated σ ended at its floor, or the σ̂ are at the RK4
  // discretization error of the fit's own integration (within
  // kExactFitDiscretization in RMS ratio): the model
  // reproduces the log to rounding or to its integrator's error (a
  // noise-free log). The std then reflect that model/integration error, not
  // noise, and an error of many "std" is no misfit (equations.md §13.5).
  bool exact_fit = false;
  // Per channel, the RMS difference between the fitted free runs at the
  // fit's RK4 step and at half of it, × 16/15 (Richardson: the error of the
  // full step); NaN when unused.
  std::array<double, kIdentChannels> discretization_std{};
  // RMSE / std of the logged channel, pooled over logs; NaN when unused
  // or (validation) without hold-out.
  std::array<double, kIdentChannels> nrmse_estimation{}, nrmse_validation{};
  long samples_estimation = 0, samples_validation = 0;
  std::vector<std::string> warnings;
  HullIdentificationSummary summary;
  // The free parameters ("m11" … "Nrr", "bias_x", "bias_y", "bias_n") the
  // logs cannot determine: those in the null space of the θ-and-bias
  // information left after the segment states are eliminated (a Schur
  // complement of JᵀJ). Found only when the covariance fails.
  std::vector<std::string> undetermined;
  HullFitFailure failure = HullFitFailure::kNone;
  std::string failure_message;  // one line naming the cause; empty when usable
};

// Estimated σ̂ whose RMS ratio to the RK4 discretization error δ of the
// fit's integration is at most this mark an exact fit (equations.md
// §13.5): a log without noise leaves residuals of about δ (the fit
// absorbs part of it into θ and trades channels); real noise is orders of
// magnitude above.
inline constexpr double kExactFitDiscretization = 2.0;

// A sample count no log can have (the result of an overflow below).
inline constexpr std::size_t kUnreachableSamples = SIZE_MAX;

// Samples per segment, round(L / Ts) ≥ 1; kUnreachableSamples when it
// overflows.
std::size_t SegmentSteps(double segment_length_s, double Ts);

// The last sample of the estimation part of an n-sample log. The 1e-9
// keeps an exact product such as 0.8 · 10 from rounding down; a positive
// hold-out keeps at least one sample, so that a tiny fraction is not
// silently none.
std::size_t EstimationEnd(std::size_t n, double holdout);

}  // namespace usvtune
