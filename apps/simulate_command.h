// `usvtune simulate`: one run of a config, written as a CSV log, a summary
// JSON and a table on stdout.
#pragma once

#include <string>
#include <vector>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct SimulateFlags {
  std::string config;             // --config
  std::vector<std::string> sets;  // --set path=value, in order
  std::string out;                // --out: CSV log; empty = none
  std::string summary;            // --summary: JSON; empty = none
  bool quiet = false;             // --quiet
};

Subcommand AddSimulateCommand(CLI::App& parent);

// The command itself, callable without the parser.
int RunSimulate(const SimulateFlags& flags);

}  // namespace usvtune::cli
