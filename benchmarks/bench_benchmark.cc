// Wall time of `usvtune bench` on configs/bench_paper.json without the
// files: the main matrix (6 variants × 5 scenarios plus the harmonic
// study's HESO[1+2] on two of them, samples recorded and reduced to the
// bench metrics) on 1 and 2 threads, the same with every log formatted as
// CSV in memory, and the studies (ω0 sweep, discretization). Target: the
// whole matrix under 3 s on two cores, so that a bench is interactive.
// batched: 1 runs compatible runs in BatchSimulator lanes (the default),
// 0 every run on the scalar Simulator (BenchOptions::batched): the ratio
// of the two is what the lanes buy the bench (issue 12 point 2).
// BM_MonteCarlo: a verify-like campaign on one thread, the draws one by one
// through the scalar Simulator (0) against RunMonteCarlo, which runs
// kDefaultLanes draws per BatchSimulator (1): the ratio of the two is what
// the batched lanes buy a campaign (issue 12 point 2).
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>

#include "analysis/monte_carlo.h"
#include "analysis/observer_bench.h"
#include "analysis/uncertainty.h"
#include "core/sim/paper_scenario.h"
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
  o.batched = state.range(2) != 0;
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
    ->ArgsProduct({{1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"threads", "logs", "batched"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Studies(benchmark::State& state) {
  const BenchConfig& c = Config();
  const std::span<const BenchRun> runs = std::span<const BenchRun>(c.runs).subspan(MainRuns(c));
  BenchOptions o;
  o.threads = 2;
  o.batched = state.range(0) != 0;
  for (auto _ : state) {
    const std::vector<BenchResult> r = RunObserverBench(runs, o);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["runs"] = static_cast<double>(runs.size());
}
BENCHMARK(BM_Studies)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("batched")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// 32 draws of the paper scenario (eq. (36) disturbance, noise, saturation),
// 100 s each: plant scale, b0 and noise level drawn.
const std::vector<Scenario>& CampaignDraws() {
  static const std::vector<Scenario> draws = [] {
    Scenario base = PaperScenario();
    base.noise.std = Eigen::Vector3d(0.01, 0.01, 0.001);
    base.controller.tau_max = Eigen::Vector3d(20.0, 20.0, 5.0);
    UncertaintySpec spec;
    spec.samples = 32;
    spec.seed = 1;
    spec.plant_scale = Distribution{Distribution::Kind::kUniform, 0.7, 1.3};
    spec.b0 = Distribution{Distribution::Kind::kNormal, 1.0, 0.1};
    return DrawScenarios(base, spec, nullptr);
  }();
  return draws;
}

void BM_MonteCarlo(benchmark::State& state) {
  const std::vector<Scenario>& draws = CampaignDraws();
  const bool batched = state.range(0) != 0;
  MonteCarloOptions o;
  o.threads = 1;
  for (auto _ : state) {
    if (batched) {
      const std::vector<MonteCarloRun> r = RunMonteCarlo(draws, o);
      benchmark::DoNotOptimize(r.data());
    } else {
      for (const Scenario& s : draws) {
        const MonteCarloRun r = RunMonteCarloCase(s, 0.0);
        benchmark::DoNotOptimize(r.max_error);
      }
    }
  }
  const double steps = static_cast<double>(draws.size()) * (draws[0].sim.steps() + 1);
  state.counters["scenario_steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarlo)->Arg(0)->Arg(1)->ArgName("batched")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
