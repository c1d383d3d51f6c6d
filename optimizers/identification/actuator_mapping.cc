#include "optimizers/identification/actuator_mapping.h"

#include <array>
#include <cmath>
#include <utility>

namespace usvtune {

ActuatorMapping ActuatorMapping::Twin(std::string left, std::string right, double lever_arm) {
  ActuatorMapping m;
  m.columns = {std::move(left), std::move(right)};
  m.B.resize(3, 2);
  // equations.md §13.8: a positive F_l − F_r turns the bow to starboard,
  // the positive yaw of the NED body frame.
  m.B << 1.0, 1.0, 0.0, 0.0, lever_arm / 2, -lever_arm / 2;
  m.lever_arm = lever_arm;
  return m;
}

Eigen::Vector3d ActuatorMapping::Tau(std::span<const double> u) const {
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double f = thrust_curve ? thrust_curve->Force(u[i]) : u[i];
    tau += B.col(static_cast<Eigen::Index>(i)) * f;
  }
  return tau;
}

std::array<bool, 3> ActuatorMapping::AbsentInputs() const {
  std::array<bool, 3> absent{};
  for (int j = 0; j < 3; ++j) absent[j] = B.cols() == 0 || (B.row(j).array() == 0.0).all();
  return absent;
}

bool ActuatorMapping::IsValid(std::string* error) const {
  const auto fail = [&](std::string why) {
    if (error) *error = std::move(why);
    return false;
  };
  if (columns.empty()) return fail("columns: at least one actuator column is needed");
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].empty()) return fail("columns[" + std::to_string(i) + "]: empty column name");
    for (std::size_t j = 0; j < i; ++j)
      if (columns[j] == columns[i])
        return fail("columns[" + std::to_string(i) + "]: \"" + columns[i] + "\" is listed twice");
  }
  if (B.cols() != static_cast<Eigen::Index>(columns.size()))
    return fail("matrix: " + std::to_string(B.cols()) + " columns for " +
                std::to_string(columns.size()) + " actuator columns");
  if (!B.allFinite()) return fail("matrix: every entry must be finite");
  const std::array<bool, 3> absent = AbsentInputs();
  if (absent[0] && absent[1] && absent[2]) return fail("matrix: all entries are 0 (no input)");
  if (thrust_curve) {
    if (!std::isfinite(thrust_curve->k1)) return fail("thrust_curve.k1: must be finite");
    if (!std::isfinite(thrust_curve->k2)) return fail("thrust_curve.k2: must be finite");
    if (thrust_curve->k1 == 0.0 && thrust_curve->k2 == 0.0)
      return fail("thrust_curve: k1 and k2 are both 0 (no thrust)");
  }
  if (identify_lever_arm && !(lever_arm && *lever_arm > 0 && std::isfinite(*lever_arm)))
    return fail("lever_arm: an identified lever arm needs the twin layout and an initial b > 0");
  if (identify_thrust_gain && !thrust_curve)
    return fail("thrust_curve: an identified thrust gain needs a thrust curve");
  return true;
}

InputGainOptions ActuatorMapping::InputGain() const {
  InputGainOptions g;
  // log g = φ_k (1, 1, 1) + φ_b (0, 0, 1), with φ_k = log(k/k₀) and
  // φ_b = log(b/b₀): the tangent coordinates are the physical parameters'.
  std::vector<Eigen::Vector3d> cols;
  if (identify_thrust_gain) {
    cols.push_back(Eigen::Vector3d::Ones());
    g.names.emplace_back(thrust_curve->k1 != 0.0 ? "thrust_curve.k1" : "thrust_curve.k2");
  }
  if (identify_lever_arm) {
    cols.push_back(Eigen::Vector3d::UnitZ());
    g.names.emplace_back("lever_arm");
  }
  g.directions.resize(3, static_cast<Eigen::Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j)
    g.directions.col(static_cast<Eigen::Index>(j)) = cols[j];
  // Reported: k = k₀ g_x (g_x = g_n = k/k₀ when b is given), b = b₀ g_n / g_x.
  if (identify_thrust_gain)
    for (const auto& [name, k] : {std::pair{"thrust_curve.k1", thrust_curve->k1},
                                  std::pair{"thrust_curve.k2", thrust_curve->k2}})
      if (k != 0.0) g.reported.push_back({name, k, Eigen::Vector3d(1, 0, 0)});
  if (identify_lever_arm)
    g.reported.push_back({"lever_arm", *lever_arm, Eigen::Vector3d(-1, 0, 1)});
  return g;
}

}  // namespace usvtune
