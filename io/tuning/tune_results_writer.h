// The results file of `usvtune tune --out`: what TuneVariants
// (optimizers/tuning/tune_variants.h) found, with the config it ran, in
// the layout io/tuning/tuned_gains_reader.h reads back (bench --gains):
//
//   { "config": the config path, "interrupted": bool, "seed": n,
//     "tune": the resolved tune section,
//     "variants": [ { "observer", "gains": {"omega0": [3], "omegac": [3],
//                                           "omegad": [3] (HESO/NHESO only)}
//                              or for "observer": "PID" {"omegac": [3], "omegaf": [3]},
//                     "cost", "default_cost" (the baseline), "stable",
//                     "breakdown": the terms of J (one scenario) or
//                                  [{"name", "breakdown"}, …] (a set),
//                     "channels": the `simulate --summary` metrics of the
//                                 first scenario at the tuned gains,
//                     "evaluations", "global_evaluations", "local_evaluations",
//                     "wall_time_s", "algorithms": {"global", "local"}, "seed",
//                     "nlopt_result": {"global", "local"}, "status",
//                     "on_bound": the gains that ended on a search bound,
//                                 e.g. ["omegad (lower)", "omega0.y (upper)"]
//                                 (optimizers/tuning/bound_flags.h),
//                     "history": [[evaluation, best cost so far], …] at
//                                each improvement, the start first,
//                     "margins": {"x", "y", "psi"}: the loop margins at the
//                                tuned gains (io/tuning/loop_margins_json.h),
//                     "constraints_met": the tune.constraints hold there }, … ],
//     "best": {"observer", "cost"},
//     "best_config": the base config with the best variant's gains,
//                    ready for `usvtune simulate` }
//
// "best" and "best_config" are left out when no variant was tuned.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "io/tuning/tune_config_reader.h"
#include "optimizers/tuning/tune_variants.h"

namespace usvtune {

// What a tune results file says it is, so that a reader given another
// usvtune file (a controller export, a config) or a later format can say so
// (io/tuning/tuned_gains_reader.h).
inline constexpr const char* kTuneResultsKind = "usvtune.tune_results";
inline constexpr int kTuneResultsVersion = 1;

// The base config (without "tune") with the variant's controller and
// gains (a "pid" controller for the PID, by bandwidth):
// what `usvtune simulate -c` runs, the results' "best_config" and the file
// `tune --config-out` writes.
nlohmann::json BestConfig(const TunedVariant& r, const TuneConfig& config);

// Keys in the order above (ordered_json). `config_path` is recorded as
// given.
nlohmann::ordered_json TuneResultsToJson(const TuneVariantsSummary& results,
                                         const TuneConfig& config, const std::string& config_path);

// TuneResultsToJson indented by 2, with a final newline.
void WriteTuneResults(std::ostream& out, const TuneVariantsSummary& results,
                      const TuneConfig& config, const std::string& config_path);

}  // namespace usvtune
