#include "optimizers/tuning/scenario_margins.h"

#include <stdexcept>

#include "core/control/linear_analysis.h"

namespace usvtune {

LoopMargins ChannelLoop::Analyze(const LoopAnalysisOptions& options) const {
  if (pid) return AnalyzePidChannelLoop(*pid, kappa, Ts, options);
  return AnalyzeChannelLoop(eso, spec, law, kappa, Ts, options);
}

std::complex<double> ChannelLoop::Gain(double omega) const {
  if (pid) return PidChannelLoopGain(*pid, kappa, Ts, omega);
  return ChannelLoopGain(eso, spec, law, kappa, Ts, omega);
}

double ChannelLoop::SpectralRadius() const {
  if (pid) return usvtune::SpectralRadius(ChannelPidClosedLoop(*pid, kappa, Ts));
  return usvtune::SpectralRadius(ChannelClosedLoop(eso, spec, law, kappa, Ts));
}

ChannelLoop ScenarioChannelLoop(const Scenario& scenario, int i) {
  using Type = ControllerOptions::Type;
  if (scenario.controller.type == Type::kOpenLoop)
    throw std::invalid_argument("loop analysis: an open-loop controller has no loop");
  const AdrcOptions& o = scenario.controller.adrc;
  ChannelLoop l;
  l.Ts = scenario.sim.Ts;
  if (scenario.controller.type == Type::kPid) {
    l.pid = scenario.controller.pid.ChannelGains(i);
    l.kappa = scenario.nominal[i] / scenario.plant[i];
    return l;
  }
  l.spec = o.ChannelSpec(i);
  l.eso = DesignDiscreteEso<double>(l.spec, o.omega0[i], l.Ts, o.form);
  l.law = ChannelLaw::FromBandwidth(o.omegac[i], o.b0, false);
  l.kappa = scenario.nominal[i] / scenario.plant[i];
  return l;
}

std::array<LoopMargins, 3> ScenarioLoopMargins(const Scenario& scenario,
                                               const LoopAnalysisOptions& options) {
  std::array<LoopMargins, 3> out;
  for (int i = 0; i < 3; ++i) out[i] = ScenarioChannelLoop(scenario, i).Analyze(options);
  return out;
}

std::array<ChannelAnalysis, 3> AnalyzeScenarioLoops(const Scenario& scenario,
                                                    const LoopAnalysisOptions& options) {
  std::array<ChannelAnalysis, 3> out;
  for (int i = 0; i < 3; ++i) {
    ChannelAnalysis& a = out[i];
    a.loop = ScenarioChannelLoop(scenario, i);
    a.margins = a.loop.Analyze(options);
    a.spectral_radius = a.loop.SpectralRadius();
    a.m_hat = scenario.nominal[i];
  }
  return out;
}

}  // namespace usvtune
