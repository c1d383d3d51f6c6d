// The input gain of equations.md §13.8: the model is driven by
//
//   M ν̇ + C(ν) ν + D(ν) ν = g ∘ τ + b,    log g = A φ,
//
// with τ the logged (or actuator-mapped) force, g > 0 one gain per DOF and
// φ the free gain parameters (the columns of A; none: g = 1, the default).
// The solver fits log g on the subspace spanned by A, so that one physical
// parameter may scale several DOFs at once (a thrust-curve gain scales
// every driven DOF: A = [1 1 1]ᵀ). What the gains mean is the caller's
// (optimizers/identification/actuator_mapping.h maps a lever arm and a
// thrust gain onto them); the solver reports each `reported` parameter
// p = p₀ Π g_i^{e_i} with its std and 95 % interval from the covariance of
// log g (delta method in log p = log p₀ + eᵀ log g). Eigen only.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace usvtune {

// A parameter reported from the gains: p = reference · Π_i g_i^{exponent_i}.
struct GainParameter {
  std::string name;        // as the report names it ("lever_arm", "thrust_curve.k1")
  double reference = 1.0;  // p at g = 1 (≠ 0): the value the log's τ was mapped with
  Eigen::Vector3d exponent = Eigen::Vector3d::Zero();
};

struct InputGainOptions {
  // Column j: d log g / dφ_j. 0 columns: g = 1, no gain block in the fit.
  Eigen::Matrix<double, 3, Eigen::Dynamic> directions = Eigen::Matrix<double, 3, 0>();
  std::vector<std::string> names;  // one per column, for the undetermined-parameter report
  std::vector<GainParameter> reported;

  bool identified() const { return directions.cols() > 0; }
  // Whether a common factor on every DOF's gain is a free direction (the
  // ones vector lies in the span of A): then the gains and the nine
  // coefficients are determined only up to that factor (equations.md
  // §13.8), and some coefficient must be held at a nonzero value.
  bool ScalesEveryInput() const;
  // "input_gain.directions: …", "input_gain.reported[0]: …".
  bool IsValid(std::string* error) const;
};

struct GainEstimate {
  std::string name;
  double value = 0.0, initial = 0.0;
  double std_dev = 0.0, lower95 = 0.0, upper95 = 0.0;  // NaN without a covariance
  std::string flag;                                    // "", "poorly excited", "no covariance"
};

// Each reported parameter at log g with covariance `log_gain_cov` (of log g,
// 3 × 3; ignored when !covariance_ok): std = |p| √(eᵀ Σ e), interval
// p exp(±1.96 √(eᵀ Σ e)) (of p's sign, like a mass's: equations.md (13.6)).
std::vector<GainEstimate> EstimateGainParameters(const InputGainOptions& options,
                                                 const Eigen::Vector3d& log_gain,
                                                 const Eigen::Matrix3d& log_gain_cov,
                                                 bool covariance_ok);

}  // namespace usvtune
