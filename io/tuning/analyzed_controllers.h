// The controllers that `usvtune analyze` (and usvtune.analyze in Python)
// analyses: the config's own, or each variant (or the one named) of a
// `usvtune tune --out` file with its gains applied to the config's
// controller; each with its loop analysis (equations.md §16).
#pragma once

#include <string>
#include <vector>

#include "io/config_reader.h"
#include "io/tuning/loop_analysis_writer.h"

namespace usvtune {

// `config_name` names the config in messages; `gains_path` is the tune results
// file ("" for the config's controller), `variant_name` one of its variants ("":
// all). Throws ConfigError.
std::vector<AnalyzedController> AnalyzeControllers(const LoadedConfig& config,
                                                   const std::string& config_name,
                                                   const std::string& gains_path,
                                                   const std::string& variant_name);

}  // namespace usvtune
