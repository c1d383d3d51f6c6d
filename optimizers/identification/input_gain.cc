#include "optimizers/identification/input_gain.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

namespace usvtune {
namespace {
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile
}  // namespace

bool InputGainOptions::ScalesEveryInput() const {
  if (!identified()) return false;
  // ones = A c for some c: the least-squares residual of A c ≈ 1 vanishes.
  const Eigen::Vector3d ones = Eigen::Vector3d::Ones();
  const Eigen::VectorXd c = directions.colPivHouseholderQr().solve(ones);
  return (directions * c - ones).norm() <= 1e-9;
}

bool InputGainOptions::IsValid(std::string* error) const {
  const auto fail = [&](std::string why) {
    if (error) *error = std::move(why);
    return false;
  };
  if (directions.cols() > 3)
    return fail("input_gain.directions: " + std::to_string(directions.cols()) +
                " columns; at most 3 (one gain per DOF)");
  if (!directions.allFinite()) return fail("input_gain.directions: every entry must be finite");
  if (identified() && directions.colPivHouseholderQr().rank() != directions.cols())
    return fail("input_gain.directions: the columns must be linearly independent");
  if (names.size() != static_cast<std::size_t>(directions.cols()))
    return fail("input_gain.names: " + std::to_string(names.size()) + " names for " +
                std::to_string(directions.cols()) + " directions");
  for (std::size_t i = 0; i < reported.size(); ++i)
    if (reported[i].reference == 0.0 || !std::isfinite(reported[i].reference) ||
        !reported[i].exponent.allFinite())
      return fail("input_gain.reported[" + std::to_string(i) +
                  "]: the reference must be finite and nonzero, the exponents finite");
  return true;
}

std::vector<GainEstimate> EstimateGainParameters(const InputGainOptions& options,
                                                 const Eigen::Vector3d& log_gain,
                                                 const Eigen::Matrix3d& log_gain_cov,
                                                 bool covariance_ok) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<GainEstimate> out;
  for (const GainParameter& p : options.reported) {
    GainEstimate e;
    e.name = p.name;
    e.initial = p.reference;
    e.value = p.reference * std::exp(p.exponent.dot(log_gain));
    const double var = p.exponent.dot(log_gain_cov * p.exponent);
    if (covariance_ok && var >= 0) {
      const double sl = std::sqrt(var);
      e.std_dev = std::abs(e.value) * sl;
      const double a = e.value * std::exp(-kZ95 * sl), b = e.value * std::exp(kZ95 * sl);
      e.lower95 = std::min(a, b);
      e.upper95 = std::max(a, b);
    } else {
      e.std_dev = e.lower95 = e.upper95 = kNaN;
      e.flag = "no covariance";
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace usvtune
