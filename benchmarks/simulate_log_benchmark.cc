// The C++ work of one Python usvtune.simulate call (python/simulate_binding.cc):
// read the config, run it with the metrics and the in-memory log, build the
// summary JSON. benchmarks/python_simulate_overhead.py times the Python call
// against this (benchmarks/RESULTS.md, "Python simulate overhead").
#include <benchmark/benchmark.h>

#include <string>

#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/config_reader.h"
#include "io/run_log_writer.h"
#include "io/run_recorder.h"
#include "io/summary_writer.h"

namespace usvtune {
namespace {

void BM_SimulateLogged(benchmark::State& state) {
  const std::string path = USVTUNE_SOURCE_DIR "/configs/paper.json";
  for (auto _ : state) {
    const LoadedConfig c = LoadConfigFile(path);
    const SimOptions& sim = c.scenario.sim;
    MetricsAccumulator metrics(sim.Ts, sim.steps(), c.steady_start);
    RunLogRecorder log(sim.steps());
    const Simulator simulator(c.scenario);
    const RunStatus status = simulator.Run(MetricsAndLogSink{&metrics, &log});
    const std::string summary = SummaryToJson(metrics.Finish(status), c).dump();
    benchmark::DoNotOptimize(summary.data());
    benchmark::DoNotOptimize(log.rows().back()[1]);
  }
}
BENCHMARK(BM_SimulateLogged)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
