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

// One wind term's coefficients on T = double or a batch's Lanes<K>
// (core/sim/lanes.h, one wind per lane), with cos β_w and sin β_w formed.
template <typename T>
struct WindCoefficients {
  T speed, rho_air, cx, cy, cn, length, frontal_area, lateral_area;
  T cos_dir, sin_dir;  // of β_w
};

inline WindCoefficients<double> MakeWindCoefficients(const WindOptions& w) {
  return {w.speed_m_s,
          w.rho_air,
          w.cx,
          w.cy,
          w.cn,
          w.length_m,
          w.frontal_area_m2,
          w.lateral_area_m2,
          std::cos(w.direction_rad),
          std::sin(w.direction_rad)};
}

// WindForce's arithmetic on T: one formula for the scalar plant and the
// lanes, so that a lane gives the scalar bits. Writes V_rw² to *v2 and the
// force to `force`, which is not finite where V_rw = 0 (the caller puts zero
// there, as WindForce does).
template <typename T>
void WindForceOf(const WindCoefficients<T>& w, const T& cos_psi, const T& sin_psi, const T& u,
                 const T& v, T* v2, T force[3]) {
  using std::sqrt;
  // cos(β_w − ψ), sin(β_w − ψ)
  const T c_rel = w.cos_dir * cos_psi + w.sin_dir * sin_psi;
  const T s_rel = w.sin_dir * cos_psi - w.cos_dir * sin_psi;
  const T u_rw = u - w.speed * c_rel;
  const T v_rw = v - w.speed * s_rel;
  *v2 = u_rw * u_rw + v_rw * v_rw;
  const T vr = sqrt(*v2);
  const T cos_g = u_rw / vr, sin_g = -v_rw / vr;
  const T q = 0.5 * w.rho_air * *v2;
  force[0] = -w.cx * cos_g * w.frontal_area * q;
  force[1] = w.cy * sin_g * w.lateral_area * q;
  force[2] = w.cn * (2.0 * sin_g * cos_g) * w.lateral_area * w.length * q;
}

// Body-frame wind force for heading ψ (given as cos ψ, sin ψ) and body
// velocity ν = [u, v, r]. γ enters only through cos γ = u_rw / V_rw and
// sin γ = −v_rw / V_rw, so no atan2 is needed.
inline Eigen::Vector3d WindForce(const WindOptions& w, double cos_psi, double sin_psi,
                                 const Eigen::Vector3d& nu_b) {
  double v2, f[3];
  WindForceOf(MakeWindCoefficients(w), cos_psi, sin_psi, nu_b[0], nu_b[1], &v2, f);
  if (v2 == 0.0) return Eigen::Vector3d::Zero();
  return {f[0], f[1], f[2]};
}

inline Eigen::Vector3d WindForce(const WindOptions& w, double psi, const Eigen::Vector3d& nu_b) {
  return WindForce(w, std::cos(psi), std::sin(psi), nu_b);
}

}  // namespace usvtune
