// Closed-loop controller steps per second (3 channels, substeps = 1, no
// recording) for every observer variant, and one full configs/paper.json
// run (T = 100 s, Ts = 0.01 s). Target: ≥ 5 M steps/s for NHESO, so that a tune (~1,300 evaluations
// of 10,000 steps) takes seconds.
#include <benchmark/benchmark.h>

#include <variant>
#include <vector>

#include "core/sim/batch_simulator.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

// A sink that keeps one number alive so the loop cannot be optimized away,
// and stores nothing: the cost of the simulation alone.
struct ChecksumSink {
  double sum = 0.0;
  void operator()(const StepSample& s) { sum += s.tau_b[0]; }
};

void BM_Steps(benchmark::State& state, ObserverKind kind) {
  Scenario sc = PaperScenario(kind);
  sc.sim.T = 10.0;
  // The paper's 10 m initial y offset destabilizes GESO, NGESO and NHESO
  // at ω0 = 10 (see tests/paper_closed_loop_test.cc); start on the
  // reference so every variant runs the full horizon.
  sc.sim.initial_state << 0.0, 10.0, Reference::kPaperHeading, 0.5, 0.0, 0.0;
  const Simulator sim(sc);
  long steps = 0;
  for (auto _ : state) {
    ChecksumSink sink;
    const RunStatus st = sim.Run(sink);
    benchmark::DoNotOptimize(sink.sum);
    if (!st.stable) state.SkipWithError("run went unstable");
    steps += st.samples;
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Steps, LESO, ObserverKind::kLeso);
BENCHMARK_CAPTURE(BM_Steps, GESO, ObserverKind::kGeso);
BENCHMARK_CAPTURE(BM_Steps, HESO, ObserverKind::kHeso);
BENCHMARK_CAPTURE(BM_Steps, NLESO, ObserverKind::kNleso);
BENCHMARK_CAPTURE(BM_Steps, NGESO, ObserverKind::kNgeso);
BENCHMARK_CAPTURE(BM_Steps, NHESO, ObserverKind::kNheso);

// The same with a configs/tune_robust.json-like disturbance: 50-component
// JONSWAP waves and a bias instead of eq. (36), and noise. Each Run
// constructs its Simulator, as a cost evaluation does, so the disturbance
// table's lookup is paid per run.
void BM_StepsWaves(benchmark::State& state, ObserverKind kind) {
  Scenario sc = PaperScenario(kind);
  sc.sim.T = 10.0;
  sc.sim.initial_state << 0.0, 10.0, Reference::kPaperHeading, 0.5, 0.0, 0.0;
  WaveOptions w;
  w.direction_rad = 0.5;
  sc.disturbances = {w, BiasDisturbance{{1.0, 1.0, 0.5}}};
  sc.noise.std = {0.01, 0.01, 0.002};
  long steps = 0;
  for (auto _ : state) {
    const Simulator sim(sc);
    ChecksumSink sink;
    const RunStatus st = sim.Run(sink);
    benchmark::DoNotOptimize(sink.sum);
    if (!st.stable) state.SkipWithError("run went unstable");
    steps += st.samples;
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_StepsWaves, HESO, ObserverKind::kHeso);
BENCHMARK_CAPTURE(BM_StepsWaves, NHESO, ObserverKind::kNheso);

// Issue 12 point 2: K scenarios in the lanes of one BatchSimulator
// (core/sim/batch_simulator.h), the setting of BM_Steps (arg 0) or of
// BM_StepsWaves (arg 1) with a different seed and hull per lane. Arg 0's
// lanes share one disturbance table (read by broadcast); arg 2 is arg 0 with
// a different ψ bias per lane, so one table per lane (read by gathers), as
// the scenarios of a robust cost have them. The rate
// counts scenario-steps: K per batched period. BM_BatchSteps runs this
// build's kDefaultLanes; BM_BatchSteps2/4/8 the other widths, to choose it.
template <int K>
struct BatchChecksumSink {
  double sum = 0.0;
  void operator()(const BatchSample<K>& s) { sum += s.tau_b[0][0]; }
};

template <int K>
void BatchSteps(benchmark::State& state, ObserverKind kind) {
  std::vector<Scenario> set;
  for (int l = 0; l < K; ++l) {
    Scenario sc = PaperScenario(kind);
    sc.sim.T = 10.0;
    sc.sim.initial_state << 0.0, 10.0, Reference::kPaperHeading, 0.5, 0.0, 0.0;
    sc.plant.m11 *= 1.0 + 0.05 * l;
    if (state.range(0) == 1) {
      WaveOptions w;
      w.direction_rad = 0.5;
      w.seed = 1 + l;
      sc.disturbances = {w, BiasDisturbance{{1.0, 1.0, 0.5}}};
      sc.noise.std = {0.01, 0.01, 0.002};
      sc.noise.seed = 1 + l;
    } else if (state.range(0) == 2) {
      std::get<BiasDisturbance>(sc.disturbances[1]).value[2] += 0.1 * l;
    }
    set.push_back(sc);
  }
  std::vector<const Scenario*> ptrs;
  for (const Scenario& sc : set) ptrs.push_back(&sc);
  long steps = 0;
  for (auto _ : state) {
    // Built per run, as the robust cost builds it per evaluation.
    const BatchSimulator<K> sim(ptrs);
    BatchChecksumSink<K> sink;
    const auto st = sim.Run(sink);
    benchmark::DoNotOptimize(sink.sum);
    for (const RunStatus& r : st) {
      if (!r.stable) state.SkipWithError("run went unstable");
      steps += r.samples;
    }
  }
  state.counters["scenario_steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["lanes"] = K;
}
void BM_BatchSteps(benchmark::State& state, ObserverKind kind) {
  BatchSteps<kDefaultLanes>(state, kind);
}
void BM_BatchSteps2(benchmark::State& state, ObserverKind kind) { BatchSteps<2>(state, kind); }
void BM_BatchSteps4(benchmark::State& state, ObserverKind kind) { BatchSteps<4>(state, kind); }
void BM_BatchSteps8(benchmark::State& state, ObserverKind kind) { BatchSteps<8>(state, kind); }
BENCHMARK_CAPTURE(BM_BatchSteps, HESO, ObserverKind::kHeso)->Arg(0)->Arg(1);
BENCHMARK_CAPTURE(BM_BatchSteps, NHESO, ObserverKind::kNheso)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK_CAPTURE(BM_BatchSteps2, NHESO, ObserverKind::kNheso)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK_CAPTURE(BM_BatchSteps4, NHESO, ObserverKind::kNheso)->Arg(0)->Arg(1);
BENCHMARK_CAPTURE(BM_BatchSteps8, NHESO, ObserverKind::kNheso)->Arg(0)->Arg(1);

// One whole configs/paper.json run with the summary metrics, design included.
void BM_PaperRun(benchmark::State& state) {
  const Scenario sc = PaperScenario(ObserverKind::kHeso);
  for (auto _ : state) {
    const Simulator sim(sc);
    const RunSummary r = Summarize(sim, 50.0);
    benchmark::DoNotOptimize(r.channel[0].rms_error);
  }
}
BENCHMARK(BM_PaperRun)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
