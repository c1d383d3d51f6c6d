// `usvtune bench`: every observer variant of a bench config on every one of
// its scenarios (io/bench/bench_config_reader.h), run on all cores by the engine of
// analysis/observer_bench.h, reported in an output directory
// (io/bench/bench_report_writer.h), then drawn by tools/plot_bench.py when Python
// with matplotlib is available.
#pragma once

#include <string>
#include <vector>

#include "apps/subcommand.h"

namespace usvtune::cli {

struct BenchFlags {
  std::string config;             // --config
  std::string gains;              // --gains tuned.json; empty: the config's shared gains
  std::string out = "bench_out";  // --out DIR
  std::vector<std::string> sets;  // --set path=value on the bench document, in order
  int threads = -1;               // --threads; < 0: the config's
  bool no_plots = false;          // --no-plots
  bool quiet = false;             // --quiet: nothing on stdout
};

Subcommand AddBenchCommand(CLI::App& parent);

int RunBench(const BenchFlags& flags);

}  // namespace usvtune::cli
