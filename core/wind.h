// Wind force on the hull, Fossen (2011) as in the paper's eq. (10), SPEC §2.
//
//   u_rw = u − V_w cos(β_w − ψ),  v_rw = v − V_w sin(β_w − ψ)
//   V_rw² = u_rw² + v_rw²,  γ = −atan2(v_rw, u_rw)
//   τ_wind = ½ ρ_a V_rw² [−c_x cos γ A_F,  c_y sin γ A_L,  c_n sin 2γ A_L L]
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace usvtune {

struct WindOptions {
  double speed_m_s = 0.0;        // V_w, wind speed [m/s]
  double direction_rad = 0.0;    // β_w, earth-frame direction the wind blows towards
  double rho_air = 1.226;        // ρ_a [kg/m³]
  double cx = 0.5, cy = 0.7, cn = 0.1;  // force coefficients [-]
  double length_m = 1.255;       // L, length overall [m]
  double frontal_area_m2 = 0.03; // A_F [m²]
  double lateral_area_m2 = 0.1;  // A_L [m²]
};

// Body-frame wind force for heading ψ and body velocity ν = [u, v, r].
inline Eigen::Vector3d WindForce(const WindOptions& w, double psi,
                                 const Eigen::Vector3d& nu_b) {
  const double rel = w.direction_rad - psi;
  const double u_rw = nu_b[0] - w.speed_m_s * std::cos(rel);
  const double v_rw = nu_b[1] - w.speed_m_s * std::sin(rel);
  const double v2 = u_rw * u_rw + v_rw * v_rw;
  const double gamma = -std::atan2(v_rw, u_rw);
  const double q = 0.5 * w.rho_air * v2;
  return {-w.cx * std::cos(gamma) * w.frontal_area_m2 * q,
          w.cy * std::sin(gamma) * w.lateral_area_m2 * q,
          w.cn * std::sin(2.0 * gamma) * w.lateral_area_m2 * w.length_m * q};
}

}  // namespace usvtune
