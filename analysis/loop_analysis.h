// Loop margins of one ADRC channel, linearized and discrete (equations.md
// §16): the observer and the law as a discrete controller U = −C(z) y, the
// plant P(z) the ZOH of κ b0 / s², the loop broken at the plant input,
// L(z) = C(z) P(z), evaluated on z = e^{jωTs}, 0 < ω < π/Ts.
//
// The current form's feedthrough from y_k to U_k is kept. For the
// N-variants the controller includes the trapezoid integral y_I of the
// measured position that the observer is fed.
#pragma once

#include <complex>

#include "core/control/control_law.h"
#include "core/control/pid_law.h"
#include "core/estimation/eso_design.h"

namespace usvtune {

struct LoopMargins {
  bool closed_loop_stable = false;  // spectral radius of the loop < 1
  // Upper gain margin: the smallest 1/|L| > 1 at a phase crossover
  // (∠L = −180°) [dB]; +inf without such a crossover.
  double gain_margin_db = 0.0;
  double phase_crossover_rad_s = 0.0;  // where it is taken (NaN if none)
  // Lower gain margin: the largest 1/|L| < 1 at a phase crossover, how far
  // the loop gain may fall (a double integrator with integral action is
  // conditionally stable) [dB, ≤ 0]; −inf without such a crossover.
  double gain_reduction_margin_db = 0.0;
  // Phase margin: 180° + ∠L (wrapped to (−180°, 180°]) at the gain
  // crossover |L| = 1 nearest −1, the smallest |PM| [deg], its frequency
  // [rad/s], and the delay margin PM / ω_gc [s], the smallest over the
  // crossovers with PM > 0. NaN without a gain crossover.
  double phase_margin_deg = 0.0;
  double gain_crossover_rad_s = 0.0;
  double delay_margin_s = 0.0;
  double ms = 0.0, mt = 0.0;  // max |1/(1+L)| and max |L/(1+L)| over the grid
  // Measurement noise (one position sample) to U: T_nu = −C/(1+L), its
  // H∞ norm over the grid and H2 norm √Σ h_k² (the RMS of U per unit white
  // noise std) [virtual-input units per m or rad].
  double noise_hinf = 0.0, noise_h2 = 0.0;
};

struct LoopAnalysisOptions {
  int grid_points = 4000;  // log-spaced ω in [1e-4, 1) π/Ts, crossings refined by bisection
};

// κ = b/b̂, the plant/nominal input-gain ratio (equations.md (11.5)).
LoopMargins AnalyzeChannelLoop(const DiscreteEso<double>& eso, const ObserverSpec& spec,
                               const ChannelLaw& law, double kappa, double Ts,
                               const LoopAnalysisOptions& options = {});

// L(e^{jωTs}) of the same loop, for plots and checks.
std::complex<double> ChannelLoopGain(const DiscreteEso<double>& eso, const ObserverSpec& spec,
                                     const ChannelLaw& law, double kappa, double Ts, double omega);

// The same for one channel of the PID baseline (equations.md §15, §16.5):
// the PID at r = 0 without its limits (the back-calculation term is then
// zero) as C(z) with state [I, q], in series with the ZOH of κ/s² (the
// PID's U is an acceleration mapped through the nominal model, b0 = 1).
LoopMargins AnalyzePidChannelLoop(const PidGains& gains, double kappa, double Ts,
                                  const LoopAnalysisOptions& options = {});
std::complex<double> PidChannelLoopGain(const PidGains& gains, double kappa, double Ts,
                                        double omega);

}  // namespace usvtune
