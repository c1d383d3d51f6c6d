// The loop margins of a scenario's ADRC or PID controller, channel by
// channel (analysis/loop_analysis.h, equations.md §16), with the plant/nominal
// input-gain ratio κ_i = m̂_ii / m_ii of the scenario, as the cost's
// spectral-radius pre-check takes it (core/sim/cost.h). The reference
// feedforward does not enter the loop (the analysis is at r = 0), and the
// input limits and rate limit, being nonlinear, are left out.
#pragma once

#include <array>
#include <complex>
#include <optional>

#include "analysis/loop_analysis.h"
#include "core/control/control_law.h"
#include "core/estimation/eso_design.h"
#include "core/sim/scenario.h"

namespace usvtune {

// One channel's linear loop: what AnalyzeChannelLoop and ChannelLoopGain
// take, or with `pid` set the PID's (AnalyzePidChannelLoop; eso, spec and
// law are then unused).
struct ChannelLoop {
  std::optional<PidGains> pid;
  DiscreteEso<double> eso;
  ObserverSpec spec;
  ChannelLaw law;
  double kappa = 1.0;  // κ = b/b̂
  double Ts = 0.0;     // [s]

  LoopMargins Analyze(const LoopAnalysisOptions& options = {}) const;
  std::complex<double> Gain(double omega) const;  // L(e^{jωTs})
  double SpectralRadius() const;                  // of the closed loop; < 1: stable
};

// Channel i (x, y, ψ) of the scenario's ADRC controller, at its first ωd,
// or of its PID. Throws std::invalid_argument for an open-loop controller.
ChannelLoop ScenarioChannelLoop(const Scenario& scenario, int i);

std::array<LoopMargins, 3> ScenarioLoopMargins(const Scenario& scenario,
                                               const LoopAnalysisOptions& options = {});

// What `usvtune analyze` reports of one channel.
struct ChannelAnalysis {
  ChannelLoop loop;
  LoopMargins margins;
  double spectral_radius = 0.0;  // of the linearized closed loop
  double m_hat = 0.0;            // m̂_ii: the noise gains ×m̂_ii are force (torque) per m (rad)
};

std::array<ChannelAnalysis, 3> AnalyzeScenarioLoops(const Scenario& scenario,
                                                    const LoopAnalysisOptions& options = {});

}  // namespace usvtune
