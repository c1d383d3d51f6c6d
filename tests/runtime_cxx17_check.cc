// The runtime as firmware builds it: C++17, -Wall -Wextra -Werror,
// -fno-exceptions, nothing but the runtime's headers (no GoogleTest, no
// Eigen). Beyond compiling, it closes the loop on the plant the LESO models
// exactly: per channel ÿ = U_applied + d with d constant, diagonal mapping,
// ZOH-exact plant steps. The LESO's A_d, B_d are the closed forms of the
// sampled chain (A_d = [[1, Ts, Ts²/2], [0, 1, Ts], [0, 0, 1]],
// B_d = [Ts²/2, Ts, 0]); the deadbeat current gain L = [1, 1.5/Ts, 1/Ts²]
// puts every eigenvalue of A_d − L C A_d at 0 (β = e^{−∞ Ts}), so f̂
// reaches d exactly after n = 3 corrections. With the error dynamics at
// e^{−ωc Ts} (ωc = 2), e decays like e^{−2 t}: after 20 s from a 1 m offset
// |e| ≈ 4e-18 · (poly t) in exact arithmetic, so the bounds below are the
// rounding floors: a few ulp of the 1–10 m positions (1e-9 in double,
// 1e-3 in float, whose ulp at 10 m is 1e-6 and the loop gains multiply it
// by ~Kp/ε_step ≈ 1e2).
#include <cmath>
#include <cstdio>

#include "runtime/adrc_controller.h"

namespace {

using usvtune::runtime::AdrcController;
using usvtune::runtime::AdrcParams;
using usvtune::runtime::InputMapping;
using usvtune::runtime::ObserverForm;

template <typename Real>
AdrcParams<Real> DeadbeatLeso(Real Ts, ObserverForm form) {
  AdrcParams<Real> p;
  p.Ts = Ts;
  p.mapping = InputMapping::kDiagonal;
  for (auto& ch : p.channel) {
    auto& o = ch.observer;
    o.form = form;
    o.n = 3;
    o.Ad[0][0] = o.Ad[1][1] = o.Ad[2][2] = Real(1);
    o.Ad[0][1] = o.Ad[1][2] = Ts;
    o.Ad[0][2] = Ts * Ts / Real(2);
    o.Bd[0] = Ts * Ts / Real(2);
    o.Bd[1] = Ts;
    // Current: L_c = [1, 1.5/Ts, 1/Ts²]; predictive: L_p = A_d L_c.
    const Real lc[3] = {Real(1), Real(1.5) / Ts, Real(1) / (Ts * Ts)};
    for (int i = 0; i < 3; ++i) {
      Real l = lc[i];
      if (form == ObserverForm::kPredictive) {
        l = Real(0);
        for (int j = 0; j < 3; ++j) l += o.Ad[i][j] * lc[j];
      }
      o.L[i] = l;
    }
    ch.kp = Real(4);
    ch.kd = Real(4);
    ch.mass = Real(2);
  }
  return p;
}

template <typename Real>
int Run(const char* name, ObserverForm form, Real tolerance) {
  const Real Ts = Real(0.01);
  const AdrcParams<Real> p = DeadbeatLeso<Real>(Ts, form);
  if (const char* error = usvtune::runtime::ValidateParams(p)) {
    std::printf("%s: invalid parameters: %s\n", name, error);
    return 1;
  }
  AdrcController<Real> controller(p);
  Real y[3] = {Real(1), Real(-2), Real(0.5)}, v[3] = {Real(0), Real(0), Real(0)};
  const Real d[3] = {Real(0.3), Real(-0.2), Real(0.05)};
  const Real r[3] = {Real(0), Real(0), Real(0)};
  const Real zero[3] = {Real(0), Real(0), Real(0)};
  Real tau[3];
  for (int k = 0; k < 2000; ++k) {
    controller.Step(y, r, zero, zero, tau);
    for (int i = 0; i < 3; ++i) {
      const Real a = tau[i] / p.channel[i].mass + d[i];  // held over the period
      y[i] += Ts * v[i] + Real(0.5) * Ts * Ts * a;
      v[i] += Ts * a;
    }
  }
  int failures = 0;
  for (int i = 0; i < 3; ++i) {
    const Real e = std::fabs(y[i] - r[i]);
    const Real ef = std::fabs(controller.disturbance(i) - d[i]);
    if (!(e <= tolerance) || !(ef <= tolerance)) {
      std::printf("%s channel %d: |e| = %g, |f̂ − d| = %g > %g\n", name, i, static_cast<double>(e),
                  static_cast<double>(ef), static_cast<double>(tolerance));
      ++failures;
    }
  }
  return failures;
}

}  // namespace

int main() {
  int failures = 0;
  failures += Run<double>("double current", ObserverForm::kCurrent, 1e-9);
  failures += Run<double>("double predictive", ObserverForm::kPredictive, 1e-9);
  failures += Run<float>("float current", ObserverForm::kCurrent, 1e-3f);
  failures += Run<float>("float predictive", ObserverForm::kPredictive, 1e-3f);
  if (failures == 0) std::printf("runtime_cxx17_check: all channels converged\n");
  return failures == 0 ? 0 : 1;
}
