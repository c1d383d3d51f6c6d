// The map from logged actuator values to the generalized force of the hull
// model, τ = g(u, θ_a) (equations.md §13.8): a 3 × n_f allocation matrix B
// applied to the actuator forces f, which are either the logged columns
// themselves or, with a static thrust curve, f_i = k1 n_i|n_i| + k2 n_i of
// logged shaft speeds n_i. The twin-thruster layout is the B of two
// parallel thrusters at ±b/2 from the centre line. The estimation code sees
// only τ; nothing here knows of files (io/identification reads the columns).
//
// The lever arm b and the thrust-curve gain k may be identified instead of
// given: τ is then mapped with their initial values b₀, k₀ and the fit
// scales it by the input gain g (input_gain.h, equations.md §13.8): an
// identified b scales the yaw input, g_n = b/b₀; an identified k every
// input, g = k/k₀; both: g_x = g_y = k/k₀, g_n = k b/(k₀ b₀).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "optimizers/identification/input_gain.h"

namespace usvtune {

struct ThrustCurve {
  double k1 = 0.0;  // f per n|n| [N / rpm²] (or whatever unit n is logged in)
  double k2 = 0.0;  // f per n [N / rpm]
  double Force(double n) const { return k1 * n * (n < 0 ? -n : n) + k2 * n; }
};

struct ActuatorMapping {
  std::vector<std::string> columns;            // logged actuator columns, in B's column order
  Eigen::Matrix<double, 3, Eigen::Dynamic> B;  // τ = B f
  std::optional<ThrustCurve> thrust_curve;     // columns are shaft speeds when set
  std::optional<double> lever_arm;             // b [m] of the twin layout (its initial value)
  bool identify_lever_arm = false;             // twin only: b is fitted
  // The thrust curve's gain is fitted: k1 and k2 scale together by k/k₀
  // (their ratio, and a coefficient of 0, stay as given).
  bool identify_thrust_gain = false;

  // Twin thrusters (columns left, right) at lever arm b: τ_x = F_l + F_r,
  // τ_y = 0, τ_n = (b/2)(F_l − F_r).
  static ActuatorMapping Twin(std::string left, std::string right, double lever_arm);

  // One logged row (one value per column) to τ.
  Eigen::Vector3d Tau(std::span<const double> u) const;
  // Which rows of B are all zero: that τ component is never excited.
  std::array<bool, 3> AbsentInputs() const;
  // "columns: …", "matrix: …", "lever_arm: …", "thrust_curve.k1: …".
  bool IsValid(std::string* error) const;
  // The input-gain block of the fit for the identified b and k (none: no
  // directions), reporting "lever_arm" and "thrust_curve.k1"/".k2" (each
  // nonzero coefficient) from the gains.
  InputGainOptions InputGain() const;
};

}  // namespace usvtune
