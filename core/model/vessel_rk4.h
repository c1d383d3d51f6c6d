// One classic RK4 step (equations.md (9.1)) of the vessel model on plain
// scalars: the simulator's plant step (PlantStepper, and BatchSimulator's
// lanes with T = Lanes<K>). Rk4Step's operations in Rk4Step's order, but
// the six state components stay scalars the compiler keeps in registers
// instead of the Vec6 temporaries of four derivative calls and their
// combinations (equations.md §9.1, "Code choice"). Rk4Step stays the
// generic one (identification on ceres::Jet, the tests' reference).
#pragma once

#include "core/model/vessel_model.h"

namespace usvtune {

// x ← x + h/6 (k1 + 2 k2 + 2 k3 + k4). `force(stage, xs, &c, &s, tau)` gives,
// at the stage state xs, the heading's cos and sin and the total body force
// τ + τ_w; stage 0, 1, 1, 2 are the stage times t0, t0 + h/2 (twice), t0 + h.
template <typename T, typename Force>
__attribute__((always_inline)) inline void VesselRk4Step(const VesselRates<T>& m, const T& h, T* x,
                                                         Force&& force) {
  const T half = h / T(2.0);
  T k1[6], k2[6], k3[6], k4[6], xs[6], tau[3], c, s;
  force(0, x, &c, &s, tau);
  VesselDerivativeScalar(m, c, s, x + 3, tau, k1);
  for (int i = 0; i < 6; ++i) xs[i] = x[i] + half * k1[i];
  force(1, xs, &c, &s, tau);
  VesselDerivativeScalar(m, c, s, xs + 3, tau, k2);
  for (int i = 0; i < 6; ++i) xs[i] = x[i] + half * k2[i];
  force(1, xs, &c, &s, tau);
  VesselDerivativeScalar(m, c, s, xs + 3, tau, k3);
  for (int i = 0; i < 6; ++i) xs[i] = x[i] + h * k3[i];
  force(2, xs, &c, &s, tau);
  VesselDerivativeScalar(m, c, s, xs + 3, tau, k4);
  const T w = h / T(6.0);
  for (int i = 0; i < 6; ++i)
    x[i] = x[i] + w * (((k1[i] + T(2.0) * k2[i]) + T(2.0) * k3[i]) + k4[i]);
}

}  // namespace usvtune
