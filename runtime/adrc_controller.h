// The embeddable ADRC of one vessel: three channels (x, y, ψ), each a
// discrete ESO (SPEC §6), the law with feedforward (SPEC §5), the rotated
// or diagonal mapping with the rate and magnitude limits (SPEC §5, §10),
// and U_applied fed back to the observer. Plain C++17 in fixed-capacity
// arrays: no allocation, no exception, no I/O, no Eigen; Real = double or
// float. The simulator's closed loop (core/sim/simulator.h) runs this class,
// so what is tuned is what is deployed.
//
// One Step per controller period k, at t_k = k Ts, in SPEC §6's order:
//   (5 of k−1) time update z̄_k = A_d ẑ_k−1 + B_d U_applied,k−1 (or the
//            predictive recursion with y_obs,k−1), deferred to here so that
//            the estimates ẑ_k stay readable after Step;
//   1. y_I,k = y_I,k−1 + Ts (y_k + y_k−1)/2 for the integral channels;
//   2. current form: ẑ_k = z̄_k + L (y_obs,k − C z̄_k);
//      at k = 0 instead ẑ_0 = [y_0 at p̂, 0 …], y_I,0 = 0, no correction;
//   3. U_k from ẑ_k and r, ṙ, r̈ at t_k; map with the measured heading;
//      rate limit from τ_k−1 (τ_−1 = 0), then magnitude; U_applied,k.
// The caller applies τ_k over [t_k, t_k+1).
#pragma once

#include <cmath>

#include "runtime/actuator_map.h"
#include "runtime/adrc_law.h"
#include "runtime/adrc_params.h"
#include "runtime/eso_channels.h"

namespace usvtune {
namespace runtime {

template <typename Real, int Capacity = kMaxStates>
class AdrcController {
 public:
  // `params` must pass ValidateParams, with every n ≤ Capacity (checked by
  // the C API and by core's converter; here only the arrays are copied).
  explicit AdrcController(const AdrcParams<Real>& params)
      : eso_(Observers(params)), map_(MakeActuatorMap(params)), Ts_(params.Ts) {
    for (int c = 0; c < kChannels; ++c) {
      const ChannelParams<Real>& ch = params.channel[c];
      kp_[c] = ch.kp;
      kd_[c] = ch.kd;
      b0_[c] = ch.b0;
      feedforward_[c] = ch.feedforward;
      integral_[c] = ch.observer.integral;
    }
    Reset();
  }

  // Back to k = 0: the next Step initialises ẑ from its measurement, and
  // τ_−1 = 0.
  void Reset() {
    started_ = false;
    for (int c = 0; c < kChannels; ++c) {
      tau_[c] = u_applied_[c] = u_[c] = y_prev_[c] = y_int_[c] = y_obs_[c] = Real(0);
    }
  }

  // One period: y_meas = measured [x, y, ψ] (earth frame [m, m, rad]), the
  // reference r, ṙ, r̈ at t_k; writes τ_k (body frame [N, N, N m]).
  void Step(const Real y_meas[kChannels], const Real r[kChannels], const Real rd[kChannels],
            const Real rdd[kChannels], Real tau[kChannels]) {
    using std::cos;
    using std::sin;
    const bool rotated = map_.mapping == InputMapping::kRotated;
    StepWithHeading(y_meas, r, rd, rdd, rotated ? cos(y_meas[2]) : Real(1),
                    rotated ? sin(y_meas[2]) : Real(0), tau);
  }

  // Same, with cos ψ_meas and sin ψ_meas given (the simulator carries them
  // from its plant step when the measurement is the true heading).
  void StepWithHeading(const Real y_meas[kChannels], const Real r[kChannels],
                       const Real rd[kChannels], const Real rdd[kChannels], Real cos_psi,
                       Real sin_psi, Real tau[kChannels]) {
    if (!started_) {
      eso_.Reset(y_meas);
      for (int c = 0; c < kChannels; ++c) {
        y_int_[c] = Real(0);
        y_obs_[c] = integral_[c] ? y_int_[c] : y_meas[c];
      }
      started_ = true;
    } else {
      eso_.Advance(u_applied_, y_obs_);
      for (int c = 0; c < kChannels; ++c) {
        if (integral_[c]) y_int_[c] += Real(0.5) * Ts_ * (y_meas[c] + y_prev_[c]);
        y_obs_[c] = integral_[c] ? y_int_[c] : y_meas[c];
      }
      eso_.Correct(y_obs_);
    }
    for (int c = 0; c < kChannels; ++c) {
      u_[c] = AdrcVirtualInput(kp_[c], kd_[c], b0_[c], feedforward_[c], r[c], rd[c], rdd[c],
                               eso_.position(c), eso_.velocity(c), eso_.disturbance(c));
      y_prev_[c] = y_meas[c];
    }
    // tau_ still holds τ_k−1, what the rate limit steps from.
    Real tau_k[kChannels];
    map_.Map(u_, cos_psi, sin_psi, tau_, tau_k, u_applied_);
    for (int c = 0; c < kChannels; ++c) tau[c] = tau_[c] = tau_k[c];
  }

  // The estimates ẑ_k that U_k used (valid after a Step).
  Real position(int c) const { return eso_.position(c); }
  Real velocity(int c) const { return eso_.velocity(c); }
  Real disturbance(int c) const { return eso_.disturbance(c); }  // f̂ [channel units/s²]
  Real state(int c, int i) const { return eso_.state(c, i); }
  const EsoChannels<Real, Capacity>& observer() const { return eso_; }
  Real virtual_input(int c) const { return u_[c]; }                  // U_k, before the limits
  Real applied_virtual_input(int c) const { return u_applied_[c]; }  // U_applied,k
  Real tau(int c) const { return tau_[c]; }                          // τ_k
  Real y_obs(int c) const { return y_obs_[c]; }                      // y_k or y_I,k

 private:
  static EsoChannels<Real, Capacity> Observers(const AdrcParams<Real>& p) {
    const ObserverParams<Real> o[kChannels] = {p.channel[0].observer, p.channel[1].observer,
                                               p.channel[2].observer};
    return EsoChannels<Real, Capacity>(o);
  }

  EsoChannels<Real, Capacity> eso_;
  ActuatorMap<Real> map_;
  Real Ts_;
  Real kp_[kChannels], kd_[kChannels], b0_[kChannels];
  bool feedforward_[kChannels], integral_[kChannels];
  bool started_ = false;
  Real tau_[kChannels], u_applied_[kChannels], u_[kChannels];
  Real y_prev_[kChannels], y_int_[kChannels], y_obs_[kChannels];
};

}  // namespace runtime
}  // namespace usvtune
