// The controller that `export` and `replay` work on: a --config's ADRC, or
// a --gains file's variant (--variant, else the file's best) applied to the
// --config or, without one, to the file's best_config; --set overrides the
// config first. Its runtime parameters are AdrcRuntimeParams of the
// simulator's designs, exactly what `simulate` runs (SPEC §14).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/sim/scenario.h"
#include "io/output_paths.h"
#include "runtime/adrc_params.h"

namespace usvtune::cli {

struct ControllerSourceFlags {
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

// --gains, --config, --variant, --set.
void AddControllerSourceOptions(CLI::App* cmd, ControllerSourceFlags* flags);

// Throws ConfigError (exit 2) on any problem with the inputs.
ControllerSource LoadControllerSource(const ControllerSourceFlags& flags);

}  // namespace usvtune::cli
