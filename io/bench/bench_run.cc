#include "io/bench/bench_run.h"

#include <chrono>
#include <span>

namespace usvtune {

std::vector<BenchResult> RunBenchConfig(const BenchConfig& c, const BenchOptions& options,
                                        const BenchLogFactory& log_from, BenchTiming* timing) {
  using Clock = std::chrono::steady_clock;
  const BenchScenarioInfo& last = c.scenarios.back();
  const std::size_t main_runs = last.first_run + last.variants.size();
  const std::span<const BenchRun> runs(c.runs);
  const auto logs = [&](std::size_t first) {
    return log_from ? log_from(first) : BenchLogCallback();
  };
  const auto start = Clock::now();
  std::vector<BenchResult> results = RunObserverBench(runs.first(main_runs), options, logs(0));
  timing->matrix_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.stop != nullptr && options.stop->load()) {
    results.resize(c.runs.size());
    return results;
  }
  const std::vector<BenchResult> studies =
      RunObserverBench(runs.subspan(main_runs), options, logs(main_runs));
  timing->total_s = std::chrono::duration<double>(Clock::now() - start).count();
  results.insert(results.end(), studies.begin(), studies.end());
  return results;
}

}  // namespace usvtune
