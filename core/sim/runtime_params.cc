#include "core/sim/runtime_params.h"

#include "core/control/control_law.h"
#include "core/estimation/eso.h"

namespace usvtune {

runtime::AdrcParams<double> AdrcRuntimeParams(const Scenario& s,
                                              const std::array<DiscreteEso<double>, 3>& designs) {
  const AdrcOptions& o = s.controller.adrc;
  const ActuatorLimits limits = s.controller.Limits();
  const double mass[3] = {s.nominal.m11, s.nominal.m22, s.nominal.m33};
  runtime::AdrcParams<double> p;
  p.Ts = s.sim.Ts;
  p.mapping = s.controller.mapping;
  for (int i = 0; i < 3; ++i) {
    runtime::ChannelParams<double>& ch = p.channel[i];
    ch.observer = RuntimeObserverParams(designs[i], PositionIndex(o.observer));
    const ChannelLaw law = ChannelLaw::FromBandwidth(o.omegac[i], o.b0, s.controller.feedforward);
    ch.kp = law.kp;
    ch.kd = law.kd;
    ch.b0 = law.b0;
    ch.feedforward = law.feedforward;
    ch.mass = mass[i];
    ch.saturate = limits.tau_max.has_value();
    ch.tau_max = ch.saturate ? (*limits.tau_max)[i] : 0.0;
    ch.rate_limit = limits.tau_rate_max.has_value();
    ch.tau_rate_max = ch.rate_limit ? (*limits.tau_rate_max)[i] : 0.0;
  }
  return p;
}

}  // namespace usvtune
