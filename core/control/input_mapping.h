// Map the earth-frame virtual inputs U (one per channel) to body-frame
// forces, equations.md §6:
//   rotated  (default): τ = M̂ J(ψ_meas)ᵀ U   (exact input gain at any heading)
//   diagonal (eqs. (12)–(13), small yaw): τ = M̂ U
// then limit the actuator, equations.md §14 (14.1): the rate first,
// τ_k ∈ [τ_k−1 − ṫ_max Ts, τ_k−1 + ṫ_max Ts], then the magnitude |τ_i| ≤ τ_max,i,
// and return the virtual input of the force actually applied,
// U_applied = J(ψ_meas) M̂⁻¹ τ_k (or M̂⁻¹ τ_k), which is what the observer is
// fed so that it does not wind up.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

namespace usvtune {

enum class InputMapping { kRotated, kDiagonal };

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

class InputMapper {
 public:
  // Ts: the controller period over which the rate limit allows one step.
  InputMapper(InputMapping mapping, const Eigen::Vector3d& nominal_mass,
              const ActuatorLimits& limits = {}, double Ts = 0.0)
      : mapping_(mapping),
        mass_(nominal_mass),
        saturate_(limits.tau_max.has_value()),
        rate_limited_(limits.tau_rate_max.has_value()),
        tau_max_(limits.tau_max.value_or(Eigen::Vector3d::Zero())),
        tau_step_(limits.tau_rate_max.value_or(Eigen::Vector3d::Zero()) * Ts) {}

  bool limited() const { return saturate_ || rate_limited_; }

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
    if (mapping_ == InputMapping::kRotated) {
      out.tau_b =
          mass_.cwiseProduct(Eigen::Vector3d(c * u[0] + s * u[1], -s * u[0] + c * u[1], u[2]));
    } else {
      out.tau_b = mass_.cwiseProduct(u);
    }
    out.u_applied = u;
    if (!limited()) return out;
    bool clipped = false;
    for (int i = 0; i < 3; ++i) {
      double applied = out.tau_b[i];
      if (rate_limited_)
        applied = std::clamp(applied, tau_prev[i] - tau_step_[i], tau_prev[i] + tau_step_[i]);
      if (saturate_) applied = std::clamp(applied, -tau_max_[i], tau_max_[i]);
      clipped |= applied != out.tau_b[i];
      out.tau_b[i] = applied;
    }
    if (clipped) {
      const Eigen::Vector3d a = out.tau_b.cwiseQuotient(mass_);
      out.u_applied = mapping_ == InputMapping::kRotated
                          ? Eigen::Vector3d(c * a[0] - s * a[1], s * a[0] + c * a[1], a[2])
                          : a;
    }
    return out;
  }

 private:
  InputMapping mapping_;
  Eigen::Vector3d mass_;
  bool saturate_, rate_limited_;
  Eigen::Vector3d tau_max_;
  Eigen::Vector3d tau_step_;  // ṫ_max Ts
};

}  // namespace usvtune
