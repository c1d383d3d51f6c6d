// The loop margins of one channel (analysis/loop_analysis.h, equations.md
// §16) as JSON, for the tune results and `usvtune analyze`:
//
//   {"closed_loop_stable", "gain_margin_db", "phase_crossover_rad_s",
//    "gain_reduction_margin_db", "phase_margin_deg", "gain_crossover_rad_s",
//    "delay_margin_s", "ms", "mt", "noise_hinf", "noise_h2"}
//
// A value that is not finite (no crossover: ±inf, NaN) is null.
#pragma once

#include <nlohmann/json.hpp>

#include "analysis/loop_analysis.h"

namespace usvtune {

nlohmann::ordered_json LoopMarginsToJson(const LoopMargins& m);

}  // namespace usvtune
