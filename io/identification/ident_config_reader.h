// Reads the `usvtune identify` config (ident.json), strictly, as the
// scenario configs are read (io/json_reader.h: unknown keys, types and
// ranges; messages "<file>: <path>: <value> <rule>"). Every key is optional:
//
//   {
//     "segment_length": 5,          multiple-shooting segment [s] (equations.md §13)
//     "holdout": 0.2,               fraction of each log kept for validation
//     "substeps": 1,                RK4 steps per sample interval
//     "channels": ["x", …],         channels to fit (default: all in the log)
//     "columns": {"x": "x_meas"},   CSV column per channel (default its name)
//     "noise_std": {"x": 0.01},     σ per channel; the others are estimated
//     "fixed": {"m33": 2.76},       parameters held at a value
//     "initial": {"m11": 25},       starts instead of the equation-error ones
//     "bias": false,                identify a constant force bias per DOF
//     "continuity_std_ratio": 0.1,  σ_cont / σ
//     "loss": {"type": "none" | "huber" | "cauchy", "scale": 3},
//     "solver": {"max_iterations", "threads", "function_tolerance",
//                "parameter_tolerance", "gradient_tolerance"},
//     "smoothing": {"window": "auto", "order": 3},   equation-error initializer
//     "sampling_tolerance": 0.01,   max relative deviation of Δt
//     "warnings": {"relative_std": 0.5, "correlation": 0.95},
//     "actuators": {                logged actuator columns instead of tau_*
//       "layout": "twin" | "matrix",
//       "columns": ["F_l", "F_r"],  twin: left, right
//       "lever_arm": 0.5,           twin: b [m], τ_n = (b/2)(F_l − F_r); or
//                                   {"identify": true, "initial": 0.5} to fit b
//       "matrix": [[…], […], […]],  matrix: B (3 rows × columns), τ = B f
//       "thrust_curve": {"k1": 1e-4, "k2": 0}   optional: f = k1 n|n| + k2 n;
//                                   a coefficient {"identify": true, "initial": …}
//                                   fits the curve's gain (needs a fixed coefficient)
//     }
//   }
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/identification/identification_log_reader.h"
#include "io/output_paths.h"
#include "optimizers/identification/solver/hull_identifier.h"

namespace usvtune {

struct IdentConfig {
  HullIdentifierOptions identifier;
  LogReadOptions log;               // columns, required, tolerance, minimum samples
  nlohmann::ordered_json resolved;  // every key, defaults filled in
  // Every file read (the config, if any), so that no output may replace one.
  std::vector<NamedPath> input_files;
};

// Without a file (path empty) the defaults apply; `overrides` are the
// --set assignments (io/config_overrides.h). Throws ConfigError.
IdentConfig LoadIdentConfigFile(const std::string& path,
                                std::span<const std::string> overrides = {});
IdentConfig LoadIdentConfigText(std::string_view text, const std::string& source,
                                std::span<const std::string> overrides = {});

}  // namespace usvtune
