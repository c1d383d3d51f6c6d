// The ADRC law of one channel, SPEC §5 (eqs. (31)–(32) with (21)):
//
//   u0 = r̈ + Kp (r − p̂) + Kd (ṙ − v̂),   U = (u0 − f̂) / b0
//
// `feedforward = false` drops r̈ and ṙ. The one implementation: core's
// ChannelLaw and the runtime controller both call it.
#pragma once

namespace usvtune {
namespace runtime {

template <typename Real>
inline Real AdrcVirtualInput(Real kp, Real kd, Real b0, bool feedforward, Real r, Real rd, Real rdd,
                             Real p_hat, Real v_hat, Real f_hat) {
  const Real ff_acc = feedforward ? rdd : Real(0);
  const Real ff_vel = feedforward ? rd : Real(0);
  const Real u0 = ff_acc + kp * (r - p_hat) + kd * (ff_vel - v_hat);
  return (u0 - f_hat) / b0;
}

}  // namespace runtime
}  // namespace usvtune
