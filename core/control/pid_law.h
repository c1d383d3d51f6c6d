// PID baseline of one channel, equations.md §15, on the measured position y:
//
//   e_k = r_k − y_k
//   D_k = a D_k−1 + Kd (1 − a) (e_k − e_k−1) / Ts,   a = 1 / (1 + ωf Ts)   (15.1)
//   U_k = [r̈_k] + Kp e_k + I_k + D_k                                      (15.2)
//   I_k+1 = I_k + Ki Ts e_k + (Ts / Tt) (U_applied,k − U_k)               (15.3)
//
// with I_0 = 0 and D_0 = 0. D_0 = 0 is what e_−1 = e_0 gives: the first
// sample has no previous error, and a derivative taken from an assumed
// e_−1 = 0 would kick U_0 by Kd (1 − a) e_0 / Ts (the derivative kick of a
// step at t = 0). U is a virtual input (an acceleration), mapped to τ like
// ADRC's (§6). [r̈_k] is present only with feedforward.
//
// Beside the law, the same first-order filter on y's difference gives a
// velocity estimate v_k = a v_k−1 + (1 − a)(y_k − y_k−1)/Ts, v_0 = 0 (what
// the simulator logs as v̂; the law does not use it).
#pragma once

#include <cmath>
#include <limits>

namespace usvtune {

// The gains of one channel; the defaults are FromBandwidth(2, 100). Tt = +inf
// disables the back-calculation.
struct PidGains {
  double kp = 12.0;                // [1/s²]
  double ki = 8.0;                 // [1/s³]
  double kd = 6.0;                 // [1/s]
  double omegaf = 100.0;           // derivative filter bandwidth ωf [rad/s]
  double tt = 0.8660254037844386;  // anti-windup tracking time Tt = √(Kd/Ki) [s]

  // (15.4): the closed loop of ÿ = U at (s + ωc)³, Tt = √(Kd / Ki).
  static PidGains FromBandwidth(double omegac, double omegaf) {
    PidGains g{3.0 * omegac * omegac, omegac * omegac * omegac, 3.0 * omegac, omegaf, 0.0};
    g.tt = DefaultTrackingTime(g.kd, g.ki);
    return g;
  }
  // √(Kd / Ki); +inf without integral action (nothing to wind up).
  static double DefaultTrackingTime(double kd, double ki) {
    return ki > 0.0 ? std::sqrt(kd / ki) : std::numeric_limits<double>::infinity();
  }
};

// The recursion (15.1)–(15.3) with its state (I, D, e_−1), plain doubles.
// Per period: VirtualInput(…) on the measurement, then, once the applied
// virtual input is known, Update(U_applied).
class ChannelPid {
 public:
  ChannelPid() = default;
  ChannelPid(const PidGains& gains, double Ts, bool feedforward)
      : g_(gains),
        Ts_(Ts),
        a_(1.0 / (1.0 + gains.omegaf * Ts)),
        aw_(Ts / gains.tt),
        feedforward_(feedforward) {}

  // Back to k = 0: I = 0, D = 0, and the next sample is the first.
  void Reset() {
    i_ = d_ = v_ = 0.0;
    first_ = true;
  }

  // (15.1)–(15.2): U_k from r_k, r̈_k and y_k; advances D and v.
  double VirtualInput(double r, double rdd, double y) {
    const double e = r - y;
    if (first_) {  // e_−1 = e_0, y_−1 = y_0: D_0 = 0, v_0 = 0
      e_prev_ = e;
      y_prev_ = y;
      first_ = false;
    }
    d_ = a_ * d_ + g_.kd * (1.0 - a_) * (e - e_prev_) / Ts_;
    v_ = a_ * v_ + (1.0 - a_) * (y - y_prev_) / Ts_;
    e_prev_ = e;
    y_prev_ = y;
    u_ = (feedforward_ ? rdd : 0.0) + g_.kp * e + i_ + d_;
    return u_;
  }

  // (15.3) with the U_applied,k of the force actually applied (after
  // saturation and the rate limit); e_k is the error VirtualInput last saw.
  void Update(double u_applied) { i_ += g_.ki * Ts_ * e_prev_ + aw_ * (u_applied - u_); }

  const PidGains& gains() const { return g_; }
  double filter_pole() const { return a_; }  // a of (15.1)
  double integral() const { return i_; }     // I_k+1 after Update, I_k before
  double derivative() const { return d_; }   // D_k
  double velocity() const { return v_; }     // v_k, the filtered ẏ

 private:
  PidGains g_;
  double Ts_ = 0.01, a_ = 0.5, aw_ = 0.0;
  bool feedforward_ = true;
  double i_ = 0.0, d_ = 0.0, v_ = 0.0, e_prev_ = 0.0, y_prev_ = 0.0, u_ = 0.0;
  bool first_ = true;
};

}  // namespace usvtune
