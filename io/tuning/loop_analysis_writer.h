// The outputs of `usvtune analyze` (apps/analyze_command.h): the loop
// analysis of each analysed controller (optimizers/tuning/scenario_margins.h,
// equations.md §16), per channel x, y, ψ, as
//
//   analysis.json  {"config", "gains" (the --gains path or null),
//                   "variants": [{"observer", "gains": {"omega0", "omegac"[,
//                   "omegad"]}, "channels": {"x": {the LoopMargins keys
//                   (io/tuning/loop_margins_json.h), "delay_margin_samples",
//                   "noise_hinf_force", "noise_h2_force" (×m̂_ii),
//                   "spectral_radius", "kappa"}, "y", "psi"}}, …]}
//   frequency_response.csv
//                  variant,channel,omega_rad_s,mag_L,phase_L_deg,mag_S,mag_T:
//                  L(e^{jωTs}) on kFrequencyPoints log-spaced ω in
//                  [1e-4, 1) π/Ts, its phase unwrapped along ω, and
//                  |S| = |1/(1+L)|, |T| = |L/(1+L)|
//
// and the table printed on stdout.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "core/sim/gains.h"
#include "optimizers/tuning/scenario_margins.h"

namespace usvtune {

struct AnalyzedController {
  ControllerVariant variant;  // an observer's ADRC or the PID
  Gains gains;
  bool has_omegad = false;
  std::array<ChannelAnalysis, 3> channels;
};

inline constexpr int kFrequencyPoints = 400;

nlohmann::ordered_json LoopAnalysisToJson(const std::vector<AnalyzedController>& analysed,
                                          const std::string& config_path,
                                          const std::string& gains_path);

void WriteFrequencyResponseCsv(std::ostream& out, const std::vector<AnalyzedController>& analysed);

// One row per variant and channel: GM (upper, lower) [dB], PM [deg], DM [s,
// samples], Ms, Mt, ‖T_nu‖∞ and ‖T_nu‖₂ ×m̂_ii, the spectral radius; "%.6g".
std::string LoopAnalysisTable(const std::vector<AnalyzedController>& analysed);

}  // namespace usvtune
