// The `simulate --summary` JSON and the table printed on stdout, both from
// a RunSummary (core/sim/run_metrics.h) and the config it ran.
//
// JSON layout:
//   { "stable": bool, "failure": "…", "t_fail": s   (the last two only when unstable),
//     "samples": rows logged, "steady_start": s, "T": s, "Ts": s,
//     "controller": "adrc" | "open_loop",
//     "observer", "observer_form", "omega0", "omegac", "omegad"   (adrc only),
//     "channels": { "x" | "y" | "psi": { "rms_error", "max_steady_error", "iae",
//                                        "effort", "tau_rms" } },
//     "state_range": { "x" | "y" | "psi" | "u" | "v" | "r": [min, max] }   (open_loop only),
//     "config": the resolved config }
// An open-loop run tracks no reference: its channels carry only "effort"
// and "tau_rms" (the excitation), and state_range says where it went.
// A non-finite or undefined metric (a run that blew up; max_steady_error of
// an unstable run, core/sim/run_metrics.h) is written as null, JSON having no
// NaN, and printed as nan.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/sim/run_metrics.h"
#include "io/config_reader.h"

namespace usvtune {

// Keys in the order above (ordered_json), the status first.
nlohmann::ordered_json SummaryToJson(const RunSummary& summary, const LoadedConfig& config);

// Channel rows × metric columns, aligned, then the status line:
// "status: stable" or "status: UNSTABLE at t = 12.34 s (tracking error
// bound exceeded)".
std::string FormatSummaryTable(const RunSummary& summary, const LoadedConfig& config);

}  // namespace usvtune
