// `usvtune identify`: hull parameters from logged data (equations.md §13). Reads the
// log CSVs (io/identification/identification_log_reader.h) and the ident.json config
// (io/identification/ident_config_reader.h), runs the multiple-shooting Ceres fit of
// optimizers/identification/solver/hull_identifier.h on all logs jointly, prints a parameter
// table and writes hull.json (io/identification/hull_file.h) atomically.
#pragma once

#include <string>
#include <vector>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct IdentifyFlags {
  std::vector<std::string> logs;  // --log, repeatable: fitted jointly
  std::string config;             // --config ident.json; empty: defaults
  std::vector<std::string> sets;  // --set path=value on the ident config
  std::string out;                // --out hull.json; empty = none
  bool quiet = false;             // --quiet: no table on stdout
};

Subcommand AddIdentifyCommand(CLI::App& parent);

int RunIdentify(const IdentifyFlags& flags);

}  // namespace usvtune::cli
