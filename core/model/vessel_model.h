// 3-DOF surface-vessel model (equations.md §2, Fossen):
//
//   η̇ = J(ψ) ν
//   M ν̇ + C(ν) ν + D(ν) ν = τ + τ_w
//
// with M = diag(m11, m22, m33), the skew-symmetric Coriolis term
//   C(ν) ν = [−m22 v r, m11 u r, (m22 − m11) u v]   (equations.md §2 fix of eq. (7))
// and the linear plus |·|·-quadratic damping
//   D(ν) ν = [Xu u + Xuu |u| u, Yv v + Yvv |v| v, Nr r + Nrr |r| r].
//
// Everything is templated on the scalar type so that the same code runs on
// double in the simulator and on ceres::Jet in identification.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace usvtune {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vec6 = Eigen::Matrix<T, 6, 1>;

// The nine positive hull coefficients (equations.md §2; the θ ordering of §13).
template <typename T>
struct HullParamsT {
  T m11, m22, m33;  // rigid-body plus added mass [kg], [kg], [kg m²]
  T Xu, Yv, Nr;     // linear damping [kg/s], [kg/s], [kg m²/s]
  T Xuu, Yvv, Nrr;  // quadratic damping [kg/m], [kg/m], [kg m²]

  static constexpr int kSize = 9;
  static constexpr std::array<std::string_view, kSize> kNames = {"m11", "m22", "m33", "Xu", "Yv",
                                                                 "Nr",  "Xuu", "Yvv", "Nrr"};

  // Access by θ index, in kNames order.
  T& operator[](int i) { return (&m11)[i]; }
  const T& operator[](int i) const { return (&m11)[i]; }
};
using HullParams = HullParamsT<double>;
static_assert(sizeof(HullParams) == 9 * sizeof(double));

// Presets of equations.md §2. `paper` is the paper's Table 2; `cybership2` is the
// diagonal part of CyberShip II (Skjetne, Smogeli, Fossen 2004).
HullParams PaperHull();
HullParams Cybership2Hull();
std::optional<HullParams> HullPreset(std::string_view name);

// Earth-fixed velocity η̇ = J(ψ) ν, eq. (5), given c = cos ψ and s = sin ψ.
template <typename T>
Vec3<T> RotateBodyToEarth(const T& c, const T& s, const Vec3<T>& nu_b) {
  return Vec3<T>(c * nu_b[0] - s * nu_b[1], s * nu_b[0] + c * nu_b[1], nu_b[2]);
}
template <typename T>
Vec3<T> RotateBodyToEarth(const T& psi, const Vec3<T>& nu_b) {
  using std::cos;
  using std::sin;
  return RotateBodyToEarth(T(cos(psi)), T(sin(psi)), nu_b);
}

// Sum of Coriolis and damping forces, C(ν)ν + D(ν)ν (equations.md §2).
template <typename T>
Vec3<T> CoriolisPlusDamping(const HullParamsT<T>& p, const Vec3<T>& nu_b) {
  using std::abs;
  const T& u = nu_b[0];
  const T& v = nu_b[1];
  const T& r = nu_b[2];
  return Vec3<T>(-p.m22 * v * r + (p.Xu + p.Xuu * abs(u)) * u,
                 p.m11 * u * r + (p.Yv + p.Yvv * abs(v)) * v,
                 (p.m22 - p.m11) * u * v + (p.Nr + p.Nrr * abs(r)) * r);
}

// Body-frame acceleration ν̇ = M⁻¹ (τ − C(ν)ν − D(ν)ν), eq. (9); `tau_b`
// is the sum of control and environmental forces.
template <typename T>
Vec3<T> BodyAcceleration(const HullParamsT<T>& p, const Vec3<T>& nu_b, const Vec3<T>& tau_b) {
  const Vec3<T> rhs = tau_b - CoriolisPlusDamping(p, nu_b);
  return Vec3<T>(rhs[0] / p.m11, rhs[1] / p.m22, rhs[2] / p.m33);
}

// Full state derivative for x = [η; ν], with cos ψ and sin ψ supplied by a
// caller that has them already (the simulator's RK4 stages).
template <typename T>
Vec6<T> VesselDerivative(const HullParamsT<T>& p, const T& cos_psi, const T& sin_psi,
                         const Vec3<T>& nu_b, const Vec3<T>& tau_b) {
  Vec6<T> dx;
  dx.template head<3>() = RotateBodyToEarth(cos_psi, sin_psi, nu_b);
  dx.template tail<3>() = BodyAcceleration(p, nu_b, tau_b);
  return dx;
}
template <typename T>
Vec6<T> VesselDerivative(const HullParamsT<T>& p, const Vec6<T>& x, const Vec3<T>& tau_b) {
  using std::cos;
  using std::sin;
  const Vec3<T> nu_b = x.template tail<3>();
  return VesselDerivative(p, T(cos(x[2])), T(sin(x[2])), nu_b, tau_b);
}

// What the simulator's RK4 stages need of the hull, formed once per run:
// the coefficients and M⁻¹'s diagonal as reciprocals, so that a stage
// multiplies where BodyAcceleration divides (equations.md §9.1, "Code
// choice": 12 divisions per RK4 step saved; the quotient then differs by
// ≤ 1 ulp, ≈ 1e-16 relative). T is double or the batch's Lanes<K>: one
// formula for both, so a lane is the scalar run to the bit.
template <typename T>
struct VesselRates {
  HullParamsT<T> p;
  T inv_m11, inv_m22, inv_m33;

  VesselRates() = default;
  explicit VesselRates(const HullParamsT<T>& hull)
      : p(hull),
        inv_m11(T(1.0) / hull.m11),
        inv_m22(T(1.0) / hull.m22),
        inv_m33(T(1.0) / hull.m33) {}
};

// ẋ = [J(ψ) ν; M⁻¹ (τ − C(ν)ν − D(ν)ν)] on plain scalars, kept in registers
// (no Vec6 temporaries): VesselDerivative's sums in its order, with
// `tau` = τ + τ_w of this stage.
template <typename T>
__attribute__((always_inline)) inline void VesselDerivativeScalar(const VesselRates<T>& m,
                                                                  const T& c, const T& s,
                                                                  const T* nu, const T* tau,
                                                                  T* dx) {
  using std::abs;
  const HullParamsT<T>& p = m.p;
  const T& u = nu[0];
  const T& v = nu[1];
  const T& r = nu[2];
  dx[0] = c * u - s * v;
  dx[1] = s * u + c * v;
  dx[2] = r;
  dx[3] = (tau[0] - (-p.m22 * v * r + (p.Xu + p.Xuu * abs(u)) * u)) * m.inv_m11;
  dx[4] = (tau[1] - (p.m11 * u * r + (p.Yv + p.Yvv * abs(v)) * v)) * m.inv_m22;
  dx[5] = (tau[2] - ((p.m22 - p.m11) * u * v + (p.Nr + p.Nrr * abs(r)) * r)) * m.inv_m33;
}

// Earth-frame acceleration η̈ = J(ψ) ν̇ + J̇(ψ) ν, with ν̇ from eq. (9) and
// J̇ = r ∂J/∂ψ (eq. (5) differentiated): what the ADRC channels ÿ_i = f_i +
// b0 U_i see (equations.md §6). `tau_b` is the sum of control and environmental forces.
template <typename T>
Vec3<T> EarthAcceleration(const HullParamsT<T>& p, const T& cos_psi, const T& sin_psi,
                          const Vec3<T>& nu_b, const Vec3<T>& tau_b) {
  const Vec3<T> nu_dot = BodyAcceleration(p, nu_b, tau_b);
  Vec3<T> eta_dd = RotateBodyToEarth(cos_psi, sin_psi, nu_dot);
  const T& r = nu_b[2];
  eta_dd[0] += r * (-sin_psi * nu_b[0] - cos_psi * nu_b[1]);
  eta_dd[1] += r * (cos_psi * nu_b[0] - sin_psi * nu_b[1]);
  return eta_dd;
}

// ½ νᵀ M ν; conserved when D = 0 and τ = 0 because νᵀ C(ν) ν = 0.
template <typename T>
T KineticEnergy(const HullParamsT<T>& p, const Vec3<T>& nu_b) {
  return T(0.5) *
         (p.m11 * nu_b[0] * nu_b[0] + p.m22 * nu_b[1] * nu_b[1] + p.m33 * nu_b[2] * nu_b[2]);
}

}  // namespace usvtune
