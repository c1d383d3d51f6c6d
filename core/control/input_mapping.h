// Map the earth-frame virtual inputs U (one per channel) to body-frame
// forces, equations.md §6:
//   rotated  (default): τ = M̂ J(ψ_meas)ᵀ U   (exact input gain at any heading)
//   diagonal (eqs. (12)–(13), small yaw): τ = M̂ U
// then saturate |τ_i| ≤ τ_max,i and return the virtual input of the force
// actually applied, U_applied = J(ψ_meas) M̂⁻¹ τ_sat (or M̂⁻¹ τ_sat), which is
// what the observer is fed so that it does not wind up.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace usvtune {

enum class InputMapping { kRotated, kDiagonal };

struct MappedInput {
  Eigen::Vector3d tau_b;      // applied body-frame force [N, N, N m]
  Eigen::Vector3d u_applied;  // its virtual input, earth-frame channel units
};

class InputMapper {
 public:
  InputMapper(InputMapping mapping, const Eigen::Vector3d& nominal_mass, bool saturate,
              const Eigen::Vector3d& tau_max)
      : mapping_(mapping), mass_(nominal_mass), saturate_(saturate), tau_max_(tau_max) {}

  MappedInput Map(const Eigen::Vector3d& u, double psi_meas) const {
    return Map(u, std::cos(psi_meas), std::sin(psi_meas));
  }

  // Same, with c = cos ψ_meas and s = sin ψ_meas given.
  MappedInput Map(const Eigen::Vector3d& u, double c, double s) const {
    MappedInput out;
    if (mapping_ == InputMapping::kRotated) {
      out.tau_b =
          mass_.cwiseProduct(Eigen::Vector3d(c * u[0] + s * u[1], -s * u[0] + c * u[1], u[2]));
    } else {
      out.tau_b = mass_.cwiseProduct(u);
    }
    out.u_applied = u;
    if (saturate_) {
      bool clipped = false;
      for (int i = 0; i < 3; ++i) {
        const double sat = std::clamp(out.tau_b[i], -tau_max_[i], tau_max_[i]);
        clipped |= sat != out.tau_b[i];
        out.tau_b[i] = sat;
      }
      if (clipped) {
        const Eigen::Vector3d a = out.tau_b.cwiseQuotient(mass_);
        out.u_applied = mapping_ == InputMapping::kRotated
                            ? Eigen::Vector3d(c * a[0] - s * a[1], s * a[0] + c * a[1], a[2])
                            : a;
      }
    }
    return out;
  }

 private:
  InputMapping mapping_;
  Eigen::Vector3d mass_;
  bool saturate_;
  Eigen::Vector3d tau_max_;
};

}  // namespace usvtune
