#include "io/bench/bench_run.h"

#include <algorithm>
#include <chrono>
#include <span>

namespace usvtune {

std::vector<BenchResult> RunBenchConfig(const BenchConfig& c, const BenchOptions& options,
                                        const BenchLogFactory& log_from, BenchTiming* timing,
                                        BenchRunRange range) {
  using Clock = std::chrono::steady_clock;
  const BenchScenarioInfo& last = c.scenarios.back();
  const std::size_t main_runs = last.first_run + last.variants.size();
  const std::size_t end = std::min(range.end, c.runs.size());
  const std::size_t first = std::min(range.first, end);
  const std::span<const BenchRun> runs = std::span(c.runs).subspan(first, end - first);
  // The range's main-matrix runs: those before main_runs.
  const std::size_t main_in_range = std::min(std::max(main_runs, first), end) - first;
  const auto logs = [&](std::size_t at) { return log_from ? log_from(at) : BenchLogCallback(); };
  const auto start = Clock::now();
  std::vector<BenchResult> results =
      RunObserverBench(runs.first(main_in_range), options, logs(first));
  timing->matrix_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.stop != nullptr && options.stop->load()) {
    results.resize(runs.size());
    return results;
  }
  const std::vector<BenchResult> studies =
      RunObserverBench(runs.subspan(main_in_range), options, logs(first + main_in_range));
  timing->total_s = std::chrono::duration<double>(Clock::now() - start).count();
  results.insert(results.end(), studies.begin(), studies.end());
  return results;
}

}  // namespace usvtune
