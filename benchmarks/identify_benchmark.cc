// Hull identification speed (equations.md §13, optimizers/identification/solver/hull_identifier.h):
// the reference case, 12,000 noisy samples (120 s at 100 Hz, all six channels, realistic sensor
// noise, σ estimated: two fits) — target under 2 s — and the growth with the log length (20, 60,
// 120, 600 s). Plus the larger version of the interval-calibration test: the 95 % coverage over
// many seeded draws. Logs are made before timing starts.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "optimizers/identification/equation_error.h"
#include "optimizers/identification/solver/hull_identifier.h"
#include "testing/foreign_log_maker.h"
#include "testing/identification_log_maker.h"

namespace usvtune {
namespace {

using testing::ExperimentSpec;

const IdentificationLog& NoisyLog(double T, double Ts) {
  static std::map<std::pair<double, double>, IdentificationLog> cache;
  auto it = cache.find({T, Ts});
  if (it == cache.end()) {
    ExperimentSpec spec;
    spec.T = T;
    spec.Ts = Ts;
    spec.noise = testing::IssueNoise();
    spec.noise_seed = 42;
    it = cache.emplace(std::make_pair(T, Ts), testing::MakeExperimentLog(spec)).first;
  }
  return it->second;
}

void Report(benchmark::State& state, const HullIdentificationResult& r, std::size_t samples) {
  const HullParams truth = Cybership2Hull();
  double worst = 0.0;
  int arg = 0;
  for (int i = 0; i < HullParams::kSize; ++i)
    if (std::abs(r.theta[i] / truth[i] - 1.0) > worst) {
      worst = std::abs(r.theta[i] / truth[i] - 1.0);
      arg = i;
    }
  state.SetLabel("worst: " + std::string(HullParams::kNames[arg]));
  state.counters["samples"] = double(samples);
  state.counters["iterations"] = r.summary.iterations;
  state.counters["fits"] = r.summary.fits;
  state.counters["segments"] = r.summary.segments;
  state.counters["solver_s"] = r.summary.solver_time_s;
  state.counters["max_rel_err"] = worst;
}

// Arg: log length [s]; 100 Hz; `threads` Ceres threads.
void IdentifyNoisy100Hz(benchmark::State& state, int threads) {
  const IdentificationLog& log = NoisyLog(double(state.range(0)), 0.01);
  HullIdentifierOptions o;
  o.threads = threads;
  HullIdentificationResult r;
  for (auto _ : state) {
    r = IdentifyHull({log}, o);
    double sink = r.summary.final_cost;
    benchmark::DoNotOptimize(sink);
  }
  Report(state, r, log.size());
}

void BM_IdentifyNoisy100Hz(benchmark::State& state) { IdentifyNoisy100Hz(state, 2); }
BENCHMARK(BM_IdentifyNoisy100Hz)
    ->Arg(20)
    ->Arg(60)
    ->Arg(120)
    ->Arg(600)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// Same, one thread: what the second core buys.
void BM_IdentifyNoisy100HzOneThread(benchmark::State& state) { IdentifyNoisy100Hz(state, 1); }
BENCHMARK(BM_IdentifyNoisy100HzOneThread)->Arg(120)->Unit(benchmark::kMillisecond)->UseRealTime();

// Interval calibration at scale: 100 seeded draws of a 60 s, 10 Hz log.
void BM_IntervalCoverage(benchmark::State& state) {
  const HullParams truth = Cybership2Hull();
  const int draws = static_cast<int>(state.range(0));
  int inside = 0, total = 0, per_param[HullParams::kSize] = {};
  // Per parameter, log θ̂ and its reported std per draw: the spread of the
  // estimates in units of that std is 1 for calibrated intervals (< 1: too
  // wide), as in tests/identification_test.cc.
  std::vector<std::array<double, HullParams::kSize>> est(draws), sd(draws);
  for (auto _ : state) {
    inside = total = 0;
    for (int& p : per_param) p = 0;
    for (int d = 0; d < draws; ++d) {
      ExperimentSpec spec;
      spec.noise = testing::IssueNoise();
      spec.noise_seed = 1000 + d;
      const HullIdentificationResult r =
          IdentifyHull({testing::MakeExperimentLog(spec)}, HullIdentifierOptions{});
      for (int i = 0; i < HullParams::kSize; ++i, ++total) {
        const bool in = r.lower95[i] <= truth[i] && truth[i] <= r.upper95[i];
        inside += in;
        per_param[i] += in;
        est[d][i] = std::log(r.theta[i]);
        sd[d][i] = r.std_dev[i] / r.theta[i];
      }
    }
  }
  double pooled = 0.0;
  for (int i = 0; i < HullParams::kSize; ++i) {
    double mean = 0.0, ss = 0.0;
    for (int d = 0; d < draws; ++d) mean += est[d][i] / draws;
    for (int d = 0; d < draws; ++d)
      ss += (est[d][i] - mean) * (est[d][i] - mean) / (sd[d][i] * sd[d][i]);
    pooled += ss;
  }
  state.counters["spread_over_std"] = std::sqrt(pooled / (HullParams::kSize * (draws - 1)));
  state.counters["coverage"] = double(inside) / total;
  for (int i = 0; i < HullParams::kSize; ++i)
    state.counters[std::string("cov_") + std::string(HullParams::kNames[i])] =
        double(per_param[i]) / draws;
}
BENCHMARK(BM_IntervalCoverage)->Arg(100)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// Issue 16: logs from an independent RK4 of the Fossen model
// (testing/foreign_log_maker.h), τ_y = 0, no quadratic damping, 120 s.
// Args: sample rate [Hz]; noise in percent of the issue's sensor noise (0, 25, 100);
// start 0 = equation error, 1 = poor (masses ×0.25, linear damping ×4,
// quadratic damping 1: every time constant 16 times too short). Counters:
// the worst relative error of the masses and linear damping, and the worst
// |θ̂ − θ| / std over the parameters off their bounds. Last arg: the
// smoother's window, 0 = automatic (the default), 3 = the fixed 3 s window
// of before (equations.md §13.2).
void BM_ForeignLog(benchmark::State& state) {
  const double rate = double(state.range(0)), noise = 0.01 * double(state.range(1));
  const double duration = double(state.range(3));
  const HullParams truth = testing::ForeignTruth();
  const IdentificationLog log = testing::MakeForeignLog(truth, rate, duration, noise, 7);
  HullIdentifierOptions o;
  if (state.range(4) > 0) o.smoothing.window_s = double(state.range(4));
  if (state.range(2) == 1)
    for (int i = 0; i < HullParams::kSize; ++i)
      o.initial[i] = i < 3 ? 0.25 * truth[i] : i < 6 ? 4 * truth[i] : 1.0;
  HullIdentificationResult r;
  for (auto _ : state) {
    r = IdentifyHull({log}, o);
    benchmark::DoNotOptimize(r);
  }
  double worst_rel = 0.0, worst_z = 0.0;
  for (int i = 0; i < HullParams::kSize; ++i) {
    if (i < 6) worst_rel = std::max(worst_rel, std::abs(r.theta[i] / truth[i] - 1.0));
    if (!r.at_bound[i] && r.std_dev[i] > 0)
      worst_z = std::max(worst_z, std::abs(r.theta[i] - truth[i]) / r.std_dev[i]);
  }
  int at_bound = 0;
  for (bool b : r.at_bound) at_bound += b;
  // Labelled by the reported std, not by the exit status: a converged fit
  // whose worst excited parameter is more than 3 std off is not "ok"
  // (issue 16: the noisy fit lands within 3 reported std). An exact fit's
  // std reflect the RK4 discretization error between the log's integrator
  // and the fit's (or rounding), not noise (equations.md §13.5), so its
  // error/std says nothing: it is labelled by its relative error.
  std::string label;
  char rel[32];
  std::snprintf(rel, sizeof rel, "%.2g", worst_rel);
  if (r.failure != HullFitFailure::kNone)
    label = "FAILED: " + r.failure_message;
  else if (r.exact_fit)
    label = std::string("exact fit, max rel. error ") + rel;
  else if (!(worst_z <= 3.0))
    label = "OFF: " + std::to_string(worst_z) + " std";
  else
    label = "within 3 std";
  state.SetLabel(label);
  state.counters["samples"] = double(log.size());
  state.counters["iterations"] = r.summary.iterations;
  state.counters["max_rel_err"] = worst_rel;
  state.counters["max_err_over_std"] = worst_z;
  state.counters["at_bound"] = at_bound;
}
// The equation-error start alone (equations.md §13.2) on the same logs:
// Args as BM_ForeignLog's first two, then the smoother's window: 0 =
// automatic (per channel from its noise), else a fixed window of that many
// seconds (3: the default before the automatic one). Counters: each mass's
// and linear damping's relative error |θ₀/θ − 1|, the worst of them, and
// the chosen half windows of u, v, r [samples].
void BM_ForeignLogStart(benchmark::State& state) {
  const double rate = double(state.range(0)), noise = 0.01 * double(state.range(1));
  const HullParams truth = testing::ForeignTruth();
  const IdentificationLog log = testing::MakeForeignLog(truth, rate, 120.0, noise, 7);
  SmoothingOptions so;
  if (state.range(2) > 0) so.window_s = double(state.range(2));
  const std::size_t end = EstimationEnd(log.size(), HullIdentifierOptions{}.holdout_fraction);
  EquationErrorResult ee;
  SmoothedLog smoothed;
  for (auto _ : state) {
    smoothed = SmoothLog(log, so);
    ee = EquationErrorEstimate({log}, {smoothed}, {end}, {}, false);
    benchmark::DoNotOptimize(ee);
  }
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double e = std::abs(ee.theta[i] / truth[i] - 1.0);
    state.counters[std::string("e_") + std::string(HullParams::kNames[i])] = e;
    worst = std::max(worst, e);
  }
  state.counters["max_rel_err"] = worst;
  state.counters["m_u"] = smoothed.half_window[3];
  state.counters["m_v"] = smoothed.half_window[4];
  state.counters["m_r"] = smoothed.half_window[5];
}
BENCHMARK(BM_ForeignLogStart)
    ->ArgsProduct({{5, 10, 20, 100}, {0, 25, 100}, {0, 3}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_ForeignLog)
    ->ArgsProduct({{5, 10, 20, 100}, {0, 25, 100}, {0, 1}, {120}, {0, 3}})
    ->Args({10, 100, 0, 900, 0})
    ->Args({10, 100, 1, 900, 0})
    ->Args({10, 100, 0, 900, 3})
    ->Args({10, 100, 1, 900, 3})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace usvtune

BENCHMARK_MAIN();
