// Wall time of `usvtune bench` on configs/bench_paper.json without the
// files: the main matrix (6 variants × 5 scenarios plus the harmonic
// study's HESO[1+2] on two of them, samples recorded and reduced to the
// bench metrics) on 1 and 2 threads, the same with every log formatted as
// CSV in memory, and the studies (ω0 sweep, discretization). Target: the
// whole matrix under 3 s on two cores, so that a bench is interactive.
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>

#include "analysis/observer_bench.h"
#include "io/bench/bench_config_reader.h"
#include "io/bench/bench_report_writer.h"

namespace usvtune {
namespace {

const BenchConfig& Config() {
  static const BenchConfig c =
      LoadBenchConfigFile(std::string(USVTUNE_SOURCE_DIR) + "/configs/bench_paper.json");
  return c;
}

std::size_t MainRuns(const BenchConfig& c) {
  return c.scenarios.back().first_run + c.scenarios.back().variants.size();
}

void BM_MainMatrix(benchmark::State& state) {
  const BenchConfig& c = Config();
  const std::span<const BenchRun> runs = std::span<const BenchRun>(c.runs).first(MainRuns(c));
  BenchOptions o;
  o.threads = static_cast<int>(state.range(0));
  const bool logs = state.range(1) != 0;
  const BenchLogCallback format = [](std::size_t, std::span<const StepSample> samples) {
    std::ostringstream out;
    WriteBenchLogCsv(samples, out);
    benchmark::DoNotOptimize(out.tellp());
  };
  for (auto _ : state) {
    const std::vector<BenchResult> r = RunObserverBench(runs, o, logs ? format : nullptr);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["runs"] = static_cast<double>(runs.size());
}
BENCHMARK(BM_MainMatrix)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "logs"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Studies(benchmark::State& state) {
  const BenchConfig& c = Config();
  const std::span<const BenchRun> runs = std::span<const BenchRun>(c.runs).subspan(MainRuns(c));
  BenchOptions o;
  o.threads = 2;
  for (auto _ : state) {
    const std::vector<BenchResult> r = RunObserverBench(runs, o);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["runs"] = static_cast<double>(runs.size());
}
BENCHMARK(BM_Studies)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
