// Cost evaluations per second (core/sim/cost.h, robust_cost.h): one
// configs/tune_paper.json-like scenario (T = 100 s, 10,000 steps), and a
// 9-scenario robust set like configs/tune_robust.json (T = 50 s, JONSWAP
// waves, noise, masses 0.8–1.3) with 1 and 2 threads. Target: 2,000
// evaluations of one variant on tune_paper in under 6 s (≥ 333
// evaluations/s), so that a tune of all six variants takes about a minute.
#include <benchmark/benchmark.h>

#include "analysis/robust_cost.h"
#include "core/sim/cost.h"
#include "core/sim/paper_scenario.h"

namespace usvtune {
namespace {

CostOptions PaperCost() {
  CostOptions c;
  c.criterion = ErrorCriterion::kItae;
  return c;
}

void BM_CostPaper(benchmark::State& state, ObserverKind kind) {
  Scenario s = PaperScenario(kind);
  // Tuned-like gains, stable from the paper's start for every variant, so
  // that each evaluation runs the whole horizon.
  s.controller.adrc.omega0 = {30.0, 30.0, 30.0};
  s.controller.adrc.omegac = {1.5, 1.5, 1.5};
  const CostOptions c = PaperCost();
  double sum = 0.0;
  for (auto _ : state) {
    const CostBreakdown b = EvaluateCost(s, c);
    sum += b.total;
    if (!b.simulated || b.status != CostStatus::kStable) state.SkipWithError(b.message.c_str());
  }
  benchmark::DoNotOptimize(sum);
  state.counters["evals/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_CostPaper, LESO, ObserverKind::kLeso)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_CostPaper, HESO, ObserverKind::kHeso)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_CostPaper, NHESO, ObserverKind::kNheso)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

std::vector<Scenario> RobustSet() {
  const double scale[9] = {1.0, 0.8, 0.9, 1.1, 1.2, 1.3, 1.2, 1.0, 1.3};
  std::vector<Scenario> set;
  for (int i = 0; i < 9; ++i) {
    Scenario s = PaperScenario(ObserverKind::kHeso);
    s.sim.T = 50.0;
    s.sim.initial_state << 0.0, 10.0, Reference::kPaperHeading, 0.5, 0.0, 0.0;
    s.plant = s.nominal;
    s.plant.m11 *= scale[i];
    s.plant.m22 *= scale[i];
    s.plant.m33 *= scale[i];
    WaveOptions w;
    w.direction_rad = 0.5;
    w.seed = 1 + i;
    s.disturbances = {w, BiasDisturbance{{1.0, 1.0, 0.5}}};
    s.noise.std = {0.01, 0.01, 0.002};
    s.noise.seed = 1 + i;
    set.push_back(s);
  }
  return set;
}

// Arg: threads; the second argument, when given, 0 turns the batched
// lanes off (RobustCostOptions::batched, issue 12 point 2): the scalar path
// in the same binary, for the before/after ratio.
void BM_RobustCost(benchmark::State& state) {
  const std::vector<Scenario> set = RobustSet();
  const CostOptions c;
  RobustCostOptions r;
  r.aggregate = Aggregate::kCvar;
  r.cvar_alpha = 0.75;
  r.threads = static_cast<int>(state.range(0));
  r.batched = state.range(1) != 0;
  double sum = 0.0;
  for (auto _ : state) sum += EvaluateRobustCost(set, c, r).value;
  benchmark::DoNotOptimize(sum);
  // One robust evaluation = 9 scenario runs of 5,000 steps.
  state.counters["evals/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["scenario_runs/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * set.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RobustCost)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
