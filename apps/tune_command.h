// `usvtune tune`: tunes ω0, ωc (and ωd) of each observer variant on a tune
// config (io/tuning/tune_config_reader.h) with TuneVariants
// (optimizers/tuning/tune_variants.h); a results table on stdout, progress
// on stderr, the results in --out (io/tuning/tune_results_writer.h) and
// the best variant's ready-to-run config in --config-out.
#pragma once

#include <string>
#include <vector>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct TuneFlags {
  std::string config;             // --config
  std::string variants;           // --variants LESO,GESO,…; empty: the config's
  std::vector<std::string> sets;  // --set path=value, in order
  std::string out;                // --out: results JSON; empty = none
  // --config-out: the best variant's ready-to-run config; empty = the
  // default, <out stem>_config.json beside --out (none without --out).
  std::string config_out;
  double max_time_s = -1.0;  // --max-time over all variants; < 0: the config's
  bool quiet = false;        // --quiet: no progress on stderr
};

Subcommand AddTuneCommand(CLI::App& parent);

int RunTune(const TuneFlags& flags);

}  // namespace usvtune::cli
