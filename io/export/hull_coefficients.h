// An identified hull (hull.json, SPEC §2's M = diag(m11, m22, m33) rigid
// body plus added mass, D(ν) = diag(Xu, Yv, Nr) + diag(Xuu|u|, Yvv|v|,
// Nrr|r|)) as the coefficients other simulators take (docs/runtime.md,
// "Hull coefficients"):
//   - VRX / Gazebo's USV dynamics plugin: added mass xDotU, yDotV, nDotR and
//     damping xU, xUU, yV, yVV, nR, nRR, written as POSITIVE magnitudes,
//     because that plugin applies the minus sign itself (its hydrodynamic
//     force is −M_A ν̇ − D(ν) ν); the link's own mass and yaw inertia carry
//     the rigid body, so the added mass is m11 − m_rb, m22 − m_rb, m33 − I_z.
//   - Fossen (MSS) block: M = diag(m11, m22, m33), D_lin = diag(Xu, Yv, Nr),
//     D_quad = diag(Xuu, Yvv, Nrr), all positive, with the model
//     M ν̇ + C(ν) ν + (D_lin + D_quad |ν|) ν = τ. Fossen's hydrodynamic
//     derivatives are the negatives: X_u̇ = −(m11 − m_rb), X_u = −Xu, …
#pragma once

#include "core/model/vessel_model.h"

namespace usvtune {

struct HullExport {
  HullParamsT<double> hull;    // the identified total masses and damping
  double rigid_mass = 0.0;     // m_rb of the simulator's link [kg]
  double rigid_inertia = 0.0;  // I_z of the simulator's link [kg m²]
};

struct VrxCoefficients {
  double xDotU, yDotV, nDotR;  // added mass [kg, kg, kg m²], ≥ 0 when m_rb ≤ m11
  double xU, xUU, yV, yVV, nR, nRR;
};

inline VrxCoefficients ToVrx(const HullExport& h) {
  const HullParamsT<double>& p = h.hull;
  return {p.m11 - h.rigid_mass,
          p.m22 - h.rigid_mass,
          p.m33 - h.rigid_inertia,
          p.Xu,
          p.Xuu,
          p.Yv,
          p.Yvv,
          p.Nr,
          p.Nrr};
}

inline constexpr const char* kVrxNames[9] = {"xDotU", "yDotV", "nDotR", "xU", "xUU",
                                             "yV",    "yVV",   "nR",    "nRR"};
inline void VrxValues(const VrxCoefficients& v, double (&out)[9]) {
  const double a[9] = {v.xDotU, v.yDotV, v.nDotR, v.xU, v.xUU, v.yV, v.yVV, v.nR, v.nRR};
  for (int i = 0; i < 9; ++i) out[i] = a[i];
}

}  // namespace usvtune
