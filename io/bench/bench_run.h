// Every run of a bench config, timed as bench.json's "timing" reports it:
// the main matrix, then the studies. One copy for `usvtune bench` and
// usvtune.bench.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "analysis/observer_bench.h"
#include "io/bench/bench_config_reader.h"
#include "io/bench/bench_report_writer.h"

namespace usvtune {

// The log callback of the batch that starts at config.runs[first] (its
// callback gets the index within the batch); null: no logs.
using BenchLogFactory = std::function<BenchLogCallback(std::size_t first)>;

// The runs [first, end) of config.runs (a process's block of them under
// MPI, docs/scale_out.md); end = npos: to the last run.
struct BenchRunRange {
  std::size_t first = 0;
  std::size_t end = static_cast<std::size_t>(-1);
};

// The results of the range's runs of config.runs, in order; timing->matrix_s
// and total_s set: the wall time until the range's main-matrix runs ended and
// until all its runs ended (timing->threads is the caller's). When
// options.stop is set after the main matrix, the studies are not started and
// their results are left default (the caller, who set the flag, discards
// them). Rethrows what a log callback throws.
std::vector<BenchResult> RunBenchConfig(const BenchConfig& config, const BenchOptions& options,
                                        const BenchLogFactory& log_from, BenchTiming* timing,
                                        BenchRunRange range = {});

}  // namespace usvtune
