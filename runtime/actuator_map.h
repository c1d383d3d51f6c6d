// Virtual inputs U (earth-frame channel units) to body-frame forces, then the
// actuator limits, SPEC §5 and §10:
//   rotated:  τ = M̂ J(ψ_meas)ᵀ U        diagonal: τ = M̂ U
//   τ_k = clamp(τ, τ_k−1 ± ṫ_max Ts), then |τ_k| ≤ τ_max
// and the virtual input of the force actually applied,
// U_applied = J(ψ_meas) M̂⁻¹ τ_k (or M̂⁻¹ τ_k), what the observer is fed so
// that it does not wind up. When nothing clips, U_applied is U itself (not
// a round trip through M̂ and J). The one implementation: core's
// InputMapper and the runtime controller both call it.
#pragma once

#include <limits>

#include "runtime/adrc_params.h"
#include "runtime/real_ops.h"

namespace usvtune {
namespace runtime {

template <typename Real>
struct ActuatorMap {
  InputMapping mapping = InputMapping::kRotated;
  Real mass[kChannels] = {Real(1), Real(1), Real(1)};  // m̂_11, m̂_22, m̂_33
  bool saturate = false, rate_limited = false;         // per map; a channel
  Real tau_max[kChannels]{};                           // without a limit holds +∞ here
  Real tau_step[kChannels]{};  // ṫ_max Ts (+∞: no rate limit on that channel)

  // c, s: cos and sin of the measured heading (read by `rotated` only);
  // tau_prev: τ_k−1 (zero before the first sample), read by the rate limit.
  void Map(const Real u[kChannels], Real c, Real s, const Real tau_prev[kChannels],
           Real tau[kChannels], Real u_applied[kChannels]) const {
    if (mapping == InputMapping::kRotated) {
      tau[0] = mass[0] * (c * u[0] + s * u[1]);
      tau[1] = mass[1] * (-s * u[0] + c * u[1]);
      tau[2] = mass[2] * u[2];
    } else {
      for (int i = 0; i < kChannels; ++i) tau[i] = mass[i] * u[i];
    }
    for (int i = 0; i < kChannels; ++i) u_applied[i] = u[i];
    if (!saturate && !rate_limited) return;
    Real applied[kChannels];
    for (int i = 0; i < kChannels; ++i) {
      applied[i] = tau[i];
      if (rate_limited)
        applied[i] = Clamp(applied[i], tau_prev[i] - tau_step[i], tau_prev[i] + tau_step[i]);
      if (saturate) applied[i] = Clamp(applied[i], -tau_max[i], tau_max[i]);
    }
    // A bool for a scalar Real, a lane mask for a lane type (real_ops.h).
    const auto clipped = (applied[0] != tau[0]) | (applied[1] != tau[1]) | (applied[2] != tau[2]);
    for (int i = 0; i < kChannels; ++i) tau[i] = applied[i];
    if (!AnyTrue(clipped)) return;
    const Real a[kChannels] = {tau[0] / mass[0], tau[1] / mass[1], tau[2] / mass[2]};
    Real ua[kChannels];
    if (mapping == InputMapping::kRotated) {
      ua[0] = c * a[0] - s * a[1];
      ua[1] = s * a[0] + c * a[1];
      ua[2] = a[2];
    } else {
      for (int i = 0; i < kChannels; ++i) ua[i] = a[i];
    }
    // Only where something clipped (for a scalar: always, here).
    for (int i = 0; i < kChannels; ++i) u_applied[i] = Select(clipped, ua[i], u_applied[i]);
  }

 private:
  // std::clamp's semantics (lo when v < lo, hi when hi < v), without <algorithm>.
  static Real Clamp(Real v, Real lo, Real hi) { return Select(v < lo, lo, Select(hi < v, hi, v)); }
};

// The map of a parameter set: a channel without a limit gets +∞ (a clamp
// that never binds), so that one flag per kind of limit suffices.
template <typename Real>
ActuatorMap<Real> MakeActuatorMap(const AdrcParams<Real>& p) {
  ActuatorMap<Real> m;
  m.mapping = p.mapping;
  const Real inf = std::numeric_limits<Real>::infinity();
  for (int i = 0; i < kChannels; ++i) {
    const ChannelParams<Real>& ch = p.channel[i];
    m.mass[i] = ch.mass;
    m.saturate |= ch.saturate;
    m.rate_limited |= ch.rate_limit;
    m.tau_max[i] = ch.saturate ? ch.tau_max : inf;
    m.tau_step[i] = ch.rate_limit ? ch.tau_rate_max * p.Ts : inf;
  }
  return m;
}

}  // namespace runtime
}  // namespace usvtune
