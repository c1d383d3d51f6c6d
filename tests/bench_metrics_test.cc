// The observer-bench metrics (analysis/observer_metrics.h, the run summary's
// core/sim/run_metrics.h, their composition in analysis/observer_bench.h)
// against values computed by hand on short synthetic signals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "analysis/observer_bench.h"
#include "analysis/observer_metrics.h"
#include "core/sim/run_metrics.h"

namespace usvtune {
namespace {

// Sums of a handful of exact binary fractions: only the final sqrt and
// division round, so 1e-15 relative is the right tolerance.
constexpr double kTol = 1e-15;

TEST(ObserverMetrics, RateRmsIsTheRmsOfTheDifferenceQuotient) {
  // Δτ = 1, 2, 3 over Ts = 0.5: rates 2, 4, 6; mean square 56/3.
  const std::vector<double> tau = {0.0, 1.0, 3.0, 6.0};
  EXPECT_NEAR(RateRms(tau, 0.5), std::sqrt(56.0 / 3.0), kTol * 5);
  // A constant input has no rate; a single sample has none defined.
  EXPECT_EQ(RateRms(std::vector<double>{2.0, 2.0, 2.0}, 0.01), 0.0);
  EXPECT_TRUE(std::isnan(RateRms(std::vector<double>{1.0}, 0.01)));
}

TEST(ObserverMetrics, RmsDifferenceCountsOnlyTheSteadyWindow) {
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0};
  const std::vector<double> a = {5.0, 1.0, 2.0, 4.0}, b = {0.0, 0.0, 0.0, 1.0};
  // k = 1, 2, 3: differences 1, 2, 3.
  EXPECT_NEAR(RmsDifferenceFrom(a, b, t, 1.0, 1.0), std::sqrt(14.0 / 3.0), kTol * 3);
  // k = 0 alone would be 5; the whole run sqrt(39/4).
  EXPECT_NEAR(RmsDifferenceFrom(a, b, t, 0.0, 1.0), std::sqrt(39.0 / 4.0), kTol * 4);
  EXPECT_TRUE(std::isnan(RmsDifferenceFrom(a, b, t, 3.5, 1.0)));
}

TEST(ObserverMetrics, WindowStartMatchesTheRunSummaryOnRoundedTimes) {
  // t_k = k Ts rounds: 7 × 0.1 = 0.7000000000000001, not 0.7. The 1e-9 Ts
  // slack keeps a sample at the window start whichever side it rounded to,
  // as MetricsAccumulator does, so both count the same samples.
  const double Ts = 0.1;
  std::vector<double> t, one;
  for (int k = 0; k <= 10; ++k) {
    t.push_back(k * Ts);
    one.push_back(k >= 7 ? 1.0 : 0.0);
  }
  const std::vector<double> zero(t.size(), 0.0);
  // Samples 7 … 10 are in the window (and 6 is not), whether t0 is written
  // 0.7 or computed as 7 × 0.1.
  EXPECT_DOUBLE_EQ(RmsDifferenceFrom(one, zero, t, 0.7, Ts), 1.0);
  EXPECT_DOUBLE_EQ(RmsDifferenceFrom(one, zero, t, 7 * Ts, Ts), 1.0);
  EXPECT_TRUE(InSteadyWindow(0.7, 7 * Ts, Ts));
  EXPECT_FALSE(InSteadyWindow(0.6, 0.7, Ts));
}

TEST(ObserverMetrics, NoiseGainIsTheStdOfTheEstimateErrorOverSigma) {
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0, 4.0};
  // p̂ − p = 100 (outside the window), then 1, 3, 1, 3: mean 2, std 1.
  const std::vector<double> p = {0.0, 10.0, 20.0, 30.0, 40.0};
  const std::vector<double> p_hat = {100.0, 11.0, 23.0, 31.0, 43.0};
  EXPECT_NEAR(NoiseGain(p_hat, p, t, 1.0, 1.0, 0.5), 2.0, kTol * 2);
  // A constant bias is not noise.
  const std::vector<double> biased = {0.5, 10.5, 20.5, 30.5, 40.5};
  EXPECT_NEAR(NoiseGain(biased, p, t, 0.0, 1.0, 0.1), 0.0, 1e-13);
  // Without noise the gain is undefined.
  EXPECT_TRUE(std::isnan(NoiseGain(p_hat, p, t, 1.0, 1.0, 0.0)));
}

TEST(ObserverMetrics, PeakAbsUntilIncludesTheEndSample) {
  const std::vector<double> t = {0.0, 0.5, 1.0, 1.5};
  const std::vector<double> x = {-3.0, 2.0, -5.0, 10.0};
  EXPECT_EQ(PeakAbsUntil(x, t, 1.0, 0.5), 5.0);
  EXPECT_EQ(PeakAbsUntil(x, t, 0.4, 0.5), 3.0);
  EXPECT_EQ(PeakAbsUntil(x, t, 2.0, 0.5), 10.0);
}

TEST(ObserverMetrics, AccumulatorsWithoutSamplesHaveNoValue) {
  // An empty window: no mean, no max, no difference quotient.
  EXPECT_TRUE(std::isnan(RmsAccumulator().Value()));
  EXPECT_TRUE(std::isnan(PeakAbsAccumulator().Value()));
  EXPECT_TRUE(std::isnan(NoiseGainAccumulator(0.1, 4).Value()));
  RateRmsAccumulator rate(0.5);
  EXPECT_TRUE(std::isnan(rate.Value()));
  rate.Add(1.0);
  EXPECT_TRUE(std::isnan(rate.Value()));
  // One difference, 2 over 0.5 s: the rate 4 exactly.
  rate.Add(3.0);
  EXPECT_EQ(rate.Value(), 4.0);
}

TEST(ObserverMetrics, NoiseGainIsUndefinedWithoutNoiseWhateverItIsFed) {
  // σ = 0 (no noise) or not a number: the ratio std/σ is undefined even
  // though the error has a spread.
  for (double sigma : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    NoiseGainAccumulator acc(sigma, 2);
    acc.Add(1.0);
    acc.Add(3.0);
    EXPECT_TRUE(std::isnan(acc.Value())) << sigma;
  }
  // σ = 0.5 and errors 1, 3: std 1, gain 2 (exact binary fractions).
  NoiseGainAccumulator acc(0.5, 2);
  acc.Add(1.0);
  acc.Add(3.0);
  EXPECT_EQ(acc.Value(), 2.0);
}

// Five samples, Ts = 0.5, K = 4, on channel x: e = 1, −2, 3, −4, 5 and
// τ = 1, 2, 3, 4, 5; p̂ − p = 0, 0, +0.1, −0.1, +0.1; f̂ − f = 0, 0, 1, 1, 1.
std::vector<StepSample> Synthetic() {
  const double e[] = {1.0, -2.0, 3.0, -4.0, 5.0};
  const double dp[] = {0.0, 0.0, 0.1, -0.1, 0.1};
  std::vector<StepSample> out;
  for (int k = 0; k < 5; ++k) {
    StepSample s;
    s.k = k;
    s.t = 0.5 * k;
    s.x.setZero();
    s.ref.r = Eigen::Vector3d(e[k], 0.0, 0.0);
    s.ref.rd.setZero();
    s.ref.rdd.setZero();
    s.tau_b = Eigen::Vector3d(k + 1.0, 0.0, 0.0);
    s.p_hat = Eigen::Vector3d(dp[k], 0.0, 0.0);
    s.f_hat = Eigen::Vector3d(k >= 2 ? 2.0 : 1.0, 0.0, 0.0);
    s.f = Eigen::Vector3d(1.0, 0.0, 0.0);
    out.push_back(s);
  }
  return out;
}

BenchRun SyntheticRun() {
  BenchRun run;
  run.config.sim.T = 2.0;
  run.config.sim.Ts = 0.5;
  run.config.noise.std = Eigen::Vector3d(0.05, 0.0, 0.0);
  run.steady_start = 1.0;
  return run;
}

TEST(BenchMetrics, RunSummaryFiguresByHand) {
  MetricsAccumulator acc(0.5, 4, 1.0);
  for (const StepSample& s : Synthetic()) acc(s);
  const ChannelMetrics m = acc.Finish(RunStatus{}).channel[0];
  EXPECT_NEAR(m.rms_error, std::sqrt(55.0 / 5.0), kTol * 4);  // all five samples
  EXPECT_EQ(m.max_steady_error, 5.0);                         // t ≥ 1 s: |3|, |−4|, |5|
  EXPECT_EQ(m.iae, 0.5 * (1 + 2 + 3 + 4));                    // k < K
  EXPECT_EQ(m.effort, 0.5 * (1 + 4 + 9 + 16));                // k < K
}

TEST(BenchMetrics, EveryMetricOfASyntheticRun) {
  const std::vector<StepSample> samples = Synthetic();
  const BenchResult r = EvaluateBenchSamples(SyntheticRun(), RunStatus{}, samples);
  const ChannelBenchMetrics& m = r.channel[0];
  EXPECT_EQ(m.max_steady_error, 5.0);
  EXPECT_NEAR(m.rms_error, std::sqrt(11.0), kTol * 4);
  EXPECT_EQ(m.iae, 5.0);
  EXPECT_EQ(m.effort, 15.0);
  EXPECT_EQ(m.fhat_error_rms, 1.0);        // f̂ − f = 1 on t ≥ 1 s
  EXPECT_NEAR(m.rate_rms, 2.0, kTol * 2);  // Δτ = 1 every 0.5 s
  EXPECT_EQ(m.peak_tau_1s, 3.0);           // τ at t = 0, 0.5, 1
  // p̂ − p on the window: 0.1, −0.1, 0.1; mean 1/30, variance 0.08/9.
  EXPECT_NEAR(m.noise_gain, std::sqrt(0.08 / 9.0) / 0.05, 1e-14);
  // Channels without noise have no noise gain.
  EXPECT_TRUE(std::isnan(r.channel[1].noise_gain));
  EXPECT_EQ(r.channel[1].max_steady_error, 0.0);
}

TEST(BenchMetrics, APidRunHasNoDisturbanceEstimationError) {
  // The PID estimates no f̂ (it logs 0), so f̂ − f measures nothing.
  BenchRun run = SyntheticRun();
  run.config.controller.type = ControllerOptions::Type::kPid;
  const BenchResult r = EvaluateBenchSamples(run, RunStatus{}, Synthetic());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isnan(r.channel[i].fhat_error_rms)) << i;
  EXPECT_EQ(r.channel[0].peak_tau_1s, 3.0);  // the rest as for the ADRC
}

TEST(BenchMetrics, AnUnstableRunHasNoSteadyWindowMetrics) {
  RunStatus failed;
  failed.stable = false;
  failed.failure = RunFailure::kErrorBound;
  failed.t_fail = 2.0;
  const BenchResult r = EvaluateBenchSamples(SyntheticRun(), failed, Synthetic());
  EXPECT_TRUE(std::isnan(r.channel[0].max_steady_error));
  EXPECT_TRUE(std::isnan(r.channel[0].fhat_error_rms));
  EXPECT_TRUE(std::isnan(r.channel[0].noise_gain));
  // The whole-run figures still describe the samples up to the failure.
  EXPECT_EQ(r.channel[0].iae, 5.0);
  EXPECT_EQ(r.channel[0].peak_tau_1s, 3.0);
}

}  // namespace
}  // namespace usvtune
