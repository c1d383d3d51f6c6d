// Monte Carlo campaigns (analysis/monte_carlo.h, equations.md §17): P(stable)
// of a plant-scale interval that crosses the linearized loop's ρ = 1
// boundary matches the fraction of the interval on the stable side within
// 3 binomial standard deviations; the thread count changes no bit; the
// statistics cover the stable runs only.
#include "analysis/monte_carlo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "analysis/uncertainty.h"
#include "core/control/linear_analysis.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

constexpr double kTs = 0.01;
constexpr double kOmega0 = 200.0, kOmegac = 2.0;

// A LESO loop whose ρ crosses 1 at a plant-gain ratio κ* ≈ 3.7: a plant
// lighter than the controller's model by 1/κ* is unstable.
Scenario BoundaryScenario() {
  Scenario s;
  s.nominal = s.plant = PaperHull();
  s.reference.type = ReferenceOptions::Type::kLine;
  s.reference.speed = 0.0;  // hold the origin: no disturbance, no noise, r = 0
  s.controller.adrc.observer = ObserverKind::kLeso;
  s.controller.adrc.omega0 = {kOmega0, kOmega0, kOmega0};
  s.controller.adrc.omegac = {kOmegac, kOmegac, kOmegac};
  s.sim.Ts = kTs;
  s.sim.T = 60.0;
  s.sim.initial_state << 0.2, 0.2, 0.02, 0.0, 0.0, 0.0;  // something to diverge from
  return s;
}

double Rho(double kappa) {
  AdrcOptions o;
  o.observer = ObserverKind::kLeso;
  const ObserverSpec spec = o.ChannelSpec(0);
  const DiscreteEso<double> eso =
      DesignDiscreteEso<double>(spec, kOmega0, kTs, ObserverForm::kCurrent);
  return SpectralRadius(
      ChannelClosedLoop(eso, spec, ChannelLaw::FromBandwidth(kOmegac, 1.0, true), kappa, kTs));
}

// κ* with ρ(κ) < 1 below and > 1 above, by bisection on [2, 8].
double KappaBoundary() {
  double lo = 2.0, hi = 8.0;
  EXPECT_LT(Rho(lo), 1.0);
  EXPECT_GT(Rho(hi), 1.0);
  for (int i = 0; i < 60; ++i) ((Rho(0.5 * (lo + hi)) < 1.0) ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

Scenario Scaled(Scenario s, double scale) {
  for (int j = 0; j < HullParams::kSize; ++j) s.plant[j] *= scale;
  return s;
}

TEST(MonteCarlo, StableFractionMatchesTheLinearBoundary) {
  // Plant scale s multiplies the masses: b = m̂/m = 1/s, κ = 1/s with b0 = 1.
  const double s_star = 1.0 / KappaBoundary();
  ASSERT_GT(s_star, 0.2);
  ASSERT_LT(s_star, 0.4);
  const Scenario base = BoundaryScenario();
  // The nonlinear run agrees with the linear loop 2 % either side of the
  // boundary. Closer in, ρ − 1 is so small that the divergence may not
  // reach the bounds within T: a band of about ±0.5 % in s (ρ − 1 ≈ 2e-3
  // per 1 % of κ) is blurred by the finite horizon, 1 % of the interval
  // below, well inside the 3σ tolerance.
  EXPECT_TRUE(RunMonteCarloCase(Scaled(base, 1.02 * s_star), 0.0).status.stable);
  EXPECT_FALSE(RunMonteCarloCase(Scaled(base, 0.98 * s_star), 0.0).status.stable);

  UncertaintySpec spec;
  spec.samples = 400;
  spec.seed = 3;
  spec.plant_scale = Distribution{Distribution::Kind::kUniform, 0.2, 0.4};
  const std::vector<Scenario> draws = DrawScenarios(base, spec, nullptr);
  MonteCarloOptions options;
  options.threads = 2;
  const MonteCarloSummary summary = SummarizeMonteCarlo(RunMonteCarlo(draws, options));
  const double p = (0.4 - s_star) / 0.2;  // stable: s > s*
  const double n = static_cast<double>(spec.samples);
  EXPECT_NEAR(summary.stable.estimate, p, 3.0 * std::sqrt(p * (1 - p) / n));
  EXPECT_EQ(summary.unstable, spec.samples - summary.stable.successes);
  EXPECT_LE(summary.stable.lower, summary.stable.estimate);
  EXPECT_GE(summary.stable.upper, summary.stable.estimate);
}

std::vector<Scenario> NoisyDraws() {
  Scenario base = PaperScenario();
  base.sim.T = 10.0;
  base.noise.std = Eigen::Vector3d(0.01, 0.01, 0.002);
  base.controller.tau_max = Eigen::Vector3d(20.0, 20.0, 5.0);
  UncertaintySpec spec;
  spec.samples = 7;
  spec.plant_scale = Distribution{Distribution::Kind::kUniform, 0.15, 1.5};
  spec.b0 = Distribution{Distribution::Kind::kNormal, 1.0, 0.3};
  return DrawScenarios(base, spec, nullptr);
}

void ExpectSameBits(double a, double b) {
  EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << a << " vs " << b;
}

TEST(MonteCarlo, ThreadCountChangesNoBit) {
  const std::vector<Scenario> draws = NoisyDraws();
  MonteCarloOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const std::vector<MonteCarloRun> a = RunMonteCarlo(draws, one), b = RunMonteCarlo(draws, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].status.stable, b[i].status.stable);
    EXPECT_EQ(a[i].status.samples, b[i].status.samples);
    for (const MonteCarloMetric& m : MonteCarloMetrics())
      ExpectSameBits(m.value(a[i], m.channel), m.value(b[i], m.channel));
  }
  const MonteCarloSummary sa = SummarizeMonteCarlo(a), sb = SummarizeMonteCarlo(b);
  EXPECT_EQ(sa.worst, sb.worst);
  for (std::size_t k = 0; k < sa.metrics.size(); ++k)
    ExpectSameBits(sa.metrics[k].p95, sb.metrics[k].p95);
}

// The campaign runs its draws kDefaultLanes at a time through the batched
// simulator (analysis/monte_carlo.h). A lane does the scalar run's IEEE
// operations in the same order (core/sim/batch_simulator.h), so every
// figure must be the scalar run's to the bit: no tolerance. The draws mix
// saturation and noise with two runs that leave a tightened error bound
// early (their lanes are masked while the others go on); a PID draw in the
// middle cannot share a batch, so its group takes the scalar path, and the
// last group is short (spare lanes).
TEST(MonteCarlo, BatchedRunsAreTheScalarRuns) {
  std::vector<Scenario> draws = NoisyDraws();
  draws[1].sim.error_bound = Eigen::Vector3d(1e-3, 1e-3, 1e-3);
  draws[6].sim.error_bound = Eigen::Vector3d(0.05, 0.05, 0.05);
  Scenario pid = draws[1];
  pid.controller.type = ControllerOptions::Type::kPid;
  draws.insert(draws.begin() + 5, pid);
  MonteCarloOptions options;
  options.threads = 2;
  const std::vector<MonteCarloRun> batched = RunMonteCarlo(draws, options);
  ASSERT_EQ(batched.size(), draws.size());
  long unstable = 0;
  for (std::size_t i = 0; i < draws.size(); ++i) {
    SCOPED_TRACE("draw " + std::to_string(i));
    const MonteCarloRun scalar = RunMonteCarloCase(draws[i], options.steady_start);
    EXPECT_EQ(batched[i].status.stable, scalar.status.stable);
    EXPECT_EQ(batched[i].status.failure, scalar.status.failure);
    EXPECT_EQ(batched[i].status.samples, scalar.status.samples);
    ExpectSameBits(batched[i].status.t_fail, scalar.status.t_fail);
    ExpectSameBits(batched[i].severity, scalar.severity);
    for (int c = 0; c < 3; ++c) {
      ExpectSameBits(batched[i].summary.channel[c].iae, scalar.summary.channel[c].iae);
      ExpectSameBits(batched[i].summary.channel[c].effort, scalar.summary.channel[c].effort);
    }
    for (const MonteCarloMetric& m : MonteCarloMetrics())
      ExpectSameBits(m.value(batched[i], m.channel), m.value(scalar, m.channel));
    unstable += !scalar.status.stable;
  }
  // The mix the comment promises: some lanes stop early, some go on.
  EXPECT_GT(unstable, 0);
  EXPECT_LT(unstable, static_cast<long>(draws.size()) - 1);
}

// Counts what the campaign's sink should: samples with some |τ_i| at τ_max,i.
struct Recorder {
  Eigen::Vector3d limit;
  long samples = 0, saturated = 0;
  double peak = 0.0;
  void operator()(const StepSample& s) {
    ++samples;
    saturated += ((s.tau_b.array().abs() - limit.array()).abs() < 1e-9 * limit.array()).any();
    peak = std::max(peak, std::abs(s.tau_b[0]));
  }
};

TEST(MonteCarlo, SaturationAndPeakForceMatchADirectRun) {
  Scenario s = PaperScenario();
  s.sim.T = 20.0;
  s.controller.tau_max = Eigen::Vector3d(8.0, 8.0, 2.0);  // often hit
  Recorder rec{*s.controller.tau_max};
  Simulator(s).Run(rec);
  const MonteCarloRun r = RunMonteCarloCase(s, 10.0);
  ASSERT_GT(rec.saturated, 0);
  EXPECT_DOUBLE_EQ(r.saturated_fraction, static_cast<double>(rec.saturated) / rec.samples);
  EXPECT_DOUBLE_EQ(r.peak_tau[0], rec.peak);
  EXPECT_LE(r.peak_tau[0], 8.0);
  s.controller.tau_max.reset();
  EXPECT_EQ(RunMonteCarloCase(s, 10.0).saturated_fraction, 0.0);
  // A rate-limited step counts as at a limit too (equations.md §14).
  const Eigen::Vector3d rate(40.0, 40.0, 10.0);
  s.controller.tau_rate_max = rate;
  long stepped = 0, samples = 0;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  Simulator(s).Run([&](const StepSample& x) {
    ++samples;
    stepped += (((x.tau_b - prev).array().abs() - rate.array() * s.sim.Ts).abs() <
                1e-9 * rate.array() * s.sim.Ts)
                   .any();
    prev = x.tau_b;
  });
  ASSERT_GT(stepped, 0);
  EXPECT_DOUBLE_EQ(RunMonteCarloCase(s, 10.0).saturated_fraction,
                   static_cast<double>(stepped) / samples);
}

MonteCarloRun FakeRun(bool stable, double e) {
  MonteCarloRun r;
  r.status.stable = stable;
  r.max_error = {e, 0.0, 0.0};
  r.severity = e / 20.0;
  return r;
}

TEST(MonteCarlo, StatisticsCoverTheStableRunsOnly) {
  std::vector<MonteCarloRun> runs = {FakeRun(true, 1.0), FakeRun(true, 3.0), FakeRun(false, 1e6),
                                     FakeRun(true, 2.0), FakeRun(false, 0.0)};
  const MonteCarloSummary s = SummarizeMonteCarlo(runs);
  EXPECT_EQ(s.stable.successes, 3);
  EXPECT_EQ(s.unstable, 2);
  const Proportion w = WilsonInterval(3, 5);
  EXPECT_EQ(s.stable.lower, w.lower);
  EXPECT_EQ(s.worst, 2);  // the first unstable run
  const MetricPercentiles& x = s.metrics[0];
  EXPECT_EQ(x.name, "max_error");
  EXPECT_EQ(x.channel, 0);
  EXPECT_DOUBLE_EQ(x.p50, 2.0);              // of {1, 2, 3}, not of the unstable 1e6
  EXPECT_DOUBLE_EQ(x.p95, 2.0 + 0.9 * 1.0);  // type 7: h = 2 · 0.95 + 1
  EXPECT_DOUBLE_EQ(x.max, 3.0);
  runs.erase(runs.begin() + 4);
  runs.erase(runs.begin() + 2);
  EXPECT_EQ(SummarizeMonteCarlo(runs).worst, 1);  // all stable: the largest severity
  for (MonteCarloRun& r : runs) r.status.stable = false;
  EXPECT_TRUE(std::isnan(SummarizeMonteCarlo(runs).metrics[0].p50));
  EXPECT_THROW(SummarizeMonteCarlo({}), std::invalid_argument);
}

}  // namespace
}  // namespace usvtune
