// Wind force on the hull, Fossen (2011) as in the paper's eq. (10), equations.md §3.
//
//   u_rw = u − V_w cos(β_w − ψ),  v_rw = v − V_w sin(β_w − ψ)
//   V_rw² = u_rw² + v_rw²,  γ = −atan2(v_rw, u_rw)
//   τ_wind = ½ ρ_a V_rw² [−c_x cos γ A_F,  c_y sin γ A_L,  c_n sin 2γ A_L L]
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace usvtune {

struct WindOptions {
  double speed_m_s = 0.0;               // V_w, wind speed [m/s]
  double direction_rad = 0.0;           // β_w, earth-frame direction the wind blows towards
  double rho_air = 1.226;               // ρ_a [kg/m³]
  double cx = 0.5, cy = 0.7, cn = 0.1;  // force coefficients [-]
  double length_m = 1.255;              // L, length overall [m]
  double frontal_area_m2 = 0.03;        // A_F [m²]
  double lateral_area_m2 = 0.1;         // A_L [m²]
};

// Body-frame wind force for heading ψ (given as cos ψ, sin ψ) and body
// velocity ν = [u, v, r]. γ enters only through cos γ = u_rw / V_rw and
// sin γ = −v_rw / V_rw, so no atan2 is needed.
inline Eigen::Vector3d WindForce(const WindOptions& w, double cos_psi, double sin_psi,
                                 const Eigen::Vector3d& nu_b) {
  const double cb = std::cos(w.direction_rad), sb = std::sin(w.direction_rad);
  // cos(β_w − ψ), sin(β_w − ψ)
  const double c_rel = cb * cos_psi + sb * sin_psi;
  const double s_rel = sb * cos_psi - cb * sin_psi;
  const double u_rw = nu_b[0] - w.speed_m_s * c_rel;
  const double v_rw = nu_b[1] - w.speed_m_s * s_rel;
  const double v2 = u_rw * u_rw + v_rw * v_rw;
  if (v2 == 0.0) return Eigen::Vector3d::Zero();
  const double vr = std::sqrt(v2);
  const double cos_g = u_rw / vr, sin_g = -v_rw / vr;
  const double q = 0.5 * w.rho_air * v2;
  return {-w.cx * cos_g * w.frontal_area_m2 * q, w.cy * sin_g * w.lateral_area_m2 * q,
          w.cn * (2.0 * sin_g * cos_g) * w.lateral_area_m2 * w.length_m * q};
}

inline Eigen::Vector3d WindForce(const WindOptions& w, double psi, const Eigen::Vector3d& nu_b) {
  return WindForce(w, std::cos(psi), std::sin(psi), nu_b);
}

}  // namespace usvtune
