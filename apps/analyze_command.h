// `usvtune analyze`: the linearized loop margins (equations.md §16) of a
// config's ADRC controller, or of each variant of a `tune --out` gains
// file applied to the config, channel by channel: a table on stdout and,
// with --out DIR, DIR as a whole (io/tuning/loop_analysis_writer.h, and
// Bode and Nyquist figures by tools/plot_analyze.py).
#pragma once

#include <string>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct AnalyzeFlags {
  std::string config;   // --config
  std::string gains;    // --gains: a `tune --out` file; empty = the config's controller
  std::string variant;  // --variant: one of the gains file's variants; empty = all
  std::string out;      // --out DIR; empty = none
  bool quiet = false;   // --quiet: no table on stdout
};

Subcommand AddAnalyzeCommand(CLI::App& parent);

int RunAnalyze(const AnalyzeFlags& flags);

}  // namespace usvtune::cli
