// The controller that `export` and `replay` work on (and usvtune.export in
// Python): a config's ADRC, or a tune results file's variant (`variant`,
// else the file's best) applied to the config or, without one, to the
// file's best_config; `sets` override the config first. Its runtime
// parameters are AdrcRuntimeParams of the simulator's designs, exactly what
// `simulate` runs (SPEC §14).
#pragma once

#include <string>
#include <vector>

#include "core/sim/scenario.h"
#include "io/output_paths.h"
#include "runtime/adrc_params.h"

namespace usvtune {

// The CLI's --config, --gains, --variant, --set; messages name them so.
struct ControllerSourceSpec {
  std::string config, gains, variant;
  std::vector<std::string> sets;
};

struct ControllerSource {
  Scenario scenario;
  runtime::AdrcParams<double> params;
  std::string source;   // the file named in exports
  std::string variant;  // "HESO", …
  std::vector<NamedPath> input_files;
};

// Throws ConfigError on any problem with the inputs.
ControllerSource LoadControllerSource(const ControllerSourceSpec& spec);

}  // namespace usvtune
