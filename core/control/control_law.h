// Bandwidth-parameterized ADRC law, eqs. (31)–(32) with (21), equations.md §6:
//
//   u0 = r̈ + Kp (r − p̂) + Kd (ṙ − v̂),   Kp = ωc²,  Kd = 2 ωc
//   U  = (u0 − f̂) / b0
//
// `feedforward = false` drops r̈ and ṙ (the paper's bare PD). The arithmetic
// is the runtime's (runtime/adrc_law.h), the one the closed loop runs.
#pragma once

#include "runtime/adrc_law.h"

namespace usvtune {

struct ChannelLaw {
  double kp = 4.0;  // ωc² [1/s²]
  double kd = 4.0;  // 2 ωc [1/s]
  double b0 = 1.0;
  bool feedforward = true;

  static ChannelLaw FromBandwidth(double omegac, double b0, bool feedforward) {
    return {omegac * omegac, 2.0 * omegac, b0, feedforward};
  }

  double VirtualInput(double r, double rd, double rdd, double p_hat, double v_hat,
                      double f_hat) const {
    return runtime::AdrcVirtualInput(kp, kd, b0, feedforward, r, rd, rdd, p_hat, v_hat, f_hat);
  }
};

}  // namespace usvtune
