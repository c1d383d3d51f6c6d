// Map the earth-frame virtual inputs U (one per channel) to body-frame
// forces, equations.md §6:
//   rotated  (default): τ = M̂ J(ψ_meas)ᵀ U   (exact input gain at any heading)
//   diagonal (eqs. (12)–(13), small yaw): τ = M̂ U
// then limit the actuator, equations.md §14 (14.1): the rate first,
// τ_k ∈ [τ_k−1 − ṫ_max Ts, τ_k−1 + ṫ_max Ts], then the magnitude |τ_i| ≤ τ_max,i,
// and return the virtual input of the force actually applied,
// U_applied = J(ψ_meas) M̂⁻¹ τ_k (or M̂⁻¹ τ_k), which is what the observer is
// fed so that it does not wind up. The arithmetic is the runtime's
// (runtime/actuator_map.h), the one the ADRC loop runs; this is its Eigen
// face for the PID loop, the analysis and the tests.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>

#include "runtime/actuator_map.h"

namespace usvtune {

using runtime::InputMapping;

// Either limit may be absent. Rates are per second; the mapper turns them
// into a step per controller period.
struct ActuatorLimits {
  std::optional<Eigen::Vector3d> tau_max;       // [N, N, N m]
  std::optional<Eigen::Vector3d> tau_rate_max;  // [N/s, N/s, N m/s]
};

struct MappedInput {
  Eigen::Vector3d tau_b;      // applied body-frame force [N, N, N m]
  Eigen::Vector3d u_applied;  // its virtual input, earth-frame channel units
};

// The runtime's map for a mapping, nominal masses and limits: an absent
// limit is +∞ on every channel (a clamp that never binds).
inline runtime::ActuatorMap<double> MakeActuatorMap(InputMapping mapping,
                                                    const Eigen::Vector3d& nominal_mass,
                                                    const ActuatorLimits& limits, double Ts) {
  runtime::ActuatorMap<double> m;
  m.mapping = mapping;
  m.saturate = limits.tau_max.has_value();
  m.rate_limited = limits.tau_rate_max.has_value();
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    m.mass[i] = nominal_mass[i];
    m.tau_max[i] = m.saturate ? (*limits.tau_max)[i] : inf;
    m.tau_step[i] = m.rate_limited ? (*limits.tau_rate_max)[i] * Ts : inf;
  }
  return m;
}

class InputMapper {
 public:
  // Ts: the controller period over which the rate limit allows one step.
  InputMapper(InputMapping mapping, const Eigen::Vector3d& nominal_mass,
              const ActuatorLimits& limits = {}, double Ts = 0.0)
      : map_(MakeActuatorMap(mapping, nominal_mass, limits, Ts)) {}

  bool limited() const { return map_.saturate || map_.rate_limited; }
  const runtime::ActuatorMap<double>& map() const { return map_; }

  // tau_prev: the force applied in the previous period (zero before the
  // first, SPEC §10's τ_−1 = 0); only the rate limit reads it.
  MappedInput Map(const Eigen::Vector3d& u, double psi_meas,
                  const Eigen::Vector3d& tau_prev = Eigen::Vector3d::Zero()) const {
    return Map(u, std::cos(psi_meas), std::sin(psi_meas), tau_prev);
  }

  // Same, with c = cos ψ_meas and s = sin ψ_meas given.
  MappedInput Map(const Eigen::Vector3d& u, double c, double s,
                  const Eigen::Vector3d& tau_prev = Eigen::Vector3d::Zero()) const {
    MappedInput out;
    map_.Map(u.data(), c, s, tau_prev.data(), out.tau_b.data(), out.u_applied.data());
    return out;
  }

 private:
  runtime::ActuatorMap<double> map_;
};

}  // namespace usvtune
