// Reads a tune config: a scenario config (io/config_reader.h) plus a
// top-level "tune" section, read here as strictly as the rest (unknown
// keys, types, ranges; messages "<file>: tune.<path>: <value> <rule>"):
//
//   "tune": {
//     "variants": ["LESO", …, "PID"],      variants to tune (default the six observers)
//     "criterion": "ISE" | "IAE" | "ITAE",
//     "weights": {"error", "effort", "rate"},   w_e, w_u, w_du ≥ 0
//     "Q": number | [3], "R": number | [3],    per-channel weights ≥ 0
//     "penalty": P > 0, "min_bandwidth_ratio": k ≥ 0 (ω0 ≥ k ωc; 0 off),
//     "per_channel": bool,
//     "bounds": {"omega0": [lo, hi], "omegac": [lo, hi], "omegad": [lo, hi],
//                "omegaf": [lo, hi] (PID derivative filter)},
//     "constraints": {"min_phase_margin_deg": PM ∈ [0, 180), "min_gain_margin_db": GM ≥ 0}
//                    (loop margins, equations.md §16.4; 0 or absent: off),
//     "global": {"algorithm", "evaluations", "local_algorithm"},
//     "local":  {"algorithm", "evaluations", "xtol_rel"},
//     "seed": n, "max_time": s,
//     "aggregate": "mean" | "max" | "cvar", "cvar_alpha": α, "threads": n,
//     "scenarios": [{"name": "…", "set": ["path=value", …]}, …]
//   }
//
// Each scenario is the base document with its own `set` assignments
// applied (the --set syntax of io/config_overrides.h), read and checked
// like any config. Without a list, the base config is the only scenario.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "analysis/robust_cost.h"
#include "core/estimation/eso_design.h"
#include "core/sim/controller_variant.h"
#include "core/sim/cost.h"
#include "io/config_reader.h"
#include "optimizers/tuning/gain_space.h"
#include "optimizers/tuning/margin_constraint.h"
#include "optimizers/tuning/tune_variants.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune {

struct TuneConfig {
  LoadedConfig base;  // the config as written (after --set)
  std::vector<std::string> scenario_names;
  std::vector<LoadedConfig> scenarios;  // the robust set; at least one
  std::vector<ControllerVariant> variants;
  CostOptions cost;
  RobustCostOptions robust;
  GainSpaceOptions gains;
  MarginConstraints constraints;
  TunerOptions tuner;            // stop and progress are left for the caller
  nlohmann::json resolved_tune;  // the tune section, defaults filled in
  // Every file read: the config and those the base and each scenario name.
  std::vector<NamedPath> input_files;
};

TuneConfig LoadTuneConfigFile(const std::string& path, std::span<const std::string> overrides = {});
TuneConfig LoadTuneConfigText(std::string_view text, const std::string& source,
                              const std::filesystem::path& base_dir,
                              std::span<const std::string> overrides = {});

// What TuneVariants searches, from the config: its variants, cost, robust
// set, gain space, constraints and tuner options; `max_time_s` >= 0
// replaces tune.max_time (the CLI's --max-time). The callbacks and the stop
// flag are left for the caller (the CLI, the Python module).
TuneVariantsOptions TuneSearchOptions(const TuneConfig& config, double max_time_s = -1.0);

// Parses "LESO,GESO,PID" (the --variants flag); throws ConfigError naming the
// bad entry and the valid ones.
std::vector<ControllerVariant> ParseVariantList(const std::string& list);

}  // namespace usvtune
