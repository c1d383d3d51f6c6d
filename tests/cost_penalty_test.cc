// The tuning cost (equations.md §11, core/sim/cost.h): its terms against the run
// metrics computed independently, the stability penalty's ordering, the
// linear pre-rejection, and the robust aggregate's thread-count
// independence. Short horizons (T = 10 s) keep it fast under sanitizers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "analysis/robust_cost.h"
#include "analysis/scenario_partition.h"
#include "core/model/waves.h"
#include "core/sim/cost.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

Scenario Short(ObserverKind k, double T = 10.0) {
  Scenario s = PaperScenario(k);
  s.sim.T = T;
  return s;
}

// Metrics accumulate their sums in a different order than the cost does,
// so they agree to a few ulps times the number of samples.
constexpr double kSumTol = 1e-12;

TEST(Cost, TermsMatchTheRunMetrics) {
  const Scenario s = Short(ObserverKind::kHeso);
  CostOptions o;
  o.criterion = ErrorCriterion::kIae;
  const CostBreakdown b = EvaluateCost(s, o);
  ASSERT_EQ(b.status, CostStatus::kStable) << b.message;
  const RunSummary m = Summarize(Simulator(s), 5.0);
  double iae = 0.0, effort = 0.0;
  const double mass[3] = {s.nominal.m11, s.nominal.m22, s.nominal.m33};
  for (int i = 0; i < 3; ++i) {
    iae += m.channel[i].iae;
    effort += m.channel[i].effort / (mass[i] * mass[i]);  // the stated scale: m̂_ii · 1 m/s²
  }
  EXPECT_NEAR(b.error, iae, kSumTol * iae);
  EXPECT_NEAR(b.effort, effort, kSumTol * effort);
  EXPECT_GT(b.rate, 0.0);
  EXPECT_NEAR(b.total, o.w_error * b.error + o.w_effort * b.effort + o.w_rate * b.rate,
              1e-15 * b.total);
  EXPECT_EQ(b.penalty, 0.0);
}

TEST(Cost, TauMaxIsTheEffortScale) {
  Scenario s = Short(ObserverKind::kHeso);
  CostOptions o;
  const CostBreakdown unscaled = EvaluateCost(s, o);
  // Limits far above any force used: the run is unchanged, only the scale.
  s.controller.tau_max = Eigen::Vector3d(1e6, 1e6, 1e6);
  const CostBreakdown scaled = EvaluateCost(s, o);
  ASSERT_EQ(scaled.status, CostStatus::kStable);
  // Σ τ²/m̂² vs Σ τ²/1e12: the ratio lies between the extreme mass ratios.
  const double lo = std::pow(std::min({s.nominal.m11, s.nominal.m22, s.nominal.m33}) / 1e6, 2);
  const double hi = std::pow(std::max({s.nominal.m11, s.nominal.m22, s.nominal.m33}) / 1e6, 2);
  EXPECT_GE(scaled.effort / unscaled.effort, lo * (1 - 1e-12));
  EXPECT_LE(scaled.effort / unscaled.effort, hi * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(scaled.error, unscaled.error);
}

TEST(Cost, IseAndItaeWeighErrorsAsDefined) {
  // ITAE ≤ T · IAE since t < T; ISE with Q = (1, 0, 0) sees only x.
  const Scenario s = Short(ObserverKind::kLeso);
  CostOptions iae, itae, ise_x;
  iae.criterion = ErrorCriterion::kIae;
  itae.criterion = ErrorCriterion::kItae;
  ise_x.criterion = ErrorCriterion::kIse;
  ise_x.Q = {1.0, 0.0, 0.0};
  const double e_iae = EvaluateCost(s, iae).error, e_itae = EvaluateCost(s, itae).error;
  EXPECT_GT(e_itae, 0.0);
  EXPECT_LT(e_itae, s.sim.T * e_iae);
  const RunSummary m = Summarize(Simulator(s), 5.0);
  // Σ_k<K e² Ts vs rms² over K+1 samples: equal up to the last sample's term.
  const double ise_from_rms =
      m.channel[0].rms_error * m.channel[0].rms_error * (s.sim.steps() + 1) * s.sim.Ts;
  EXPECT_LE(EvaluateCost(s, ise_x).error, ise_from_rms * (1 + 1e-12));
  EXPECT_GT(EvaluateCost(s, ise_x).error, 0.99 * ise_from_rms);
}

TEST(Cost, UnstableGainsCostMoreThanAnyStableRun) {
  CostOptions o;
  // ωc Ts = 5: the sampled PD loop cannot keep up. (ω0 Ts = 10 alone is
  // not unstable here: the observer designed on the discretized model puts
  // its poles at e^{−ω0 Ts} ≈ 0, a deadbeat observer; see ObserverDeadbeat.)
  for (ObserverKind k : {ObserverKind::kLeso, ObserverKind::kHeso, ObserverKind::kNgeso}) {
    Scenario s = Short(k);
    s.controller.adrc.omega0 = {1000.0, 1000.0, 1000.0};
    s.controller.adrc.omegac = {500.0, 500.0, 500.0};
    const CostBreakdown b = EvaluateCost(s, o);
    EXPECT_EQ(b.status, CostStatus::kLinearUnstable) << ObserverName(k);
    EXPECT_FALSE(b.simulated);
    EXPECT_GT(b.spectral_radius, 1.0);
    // Worse than a failure at t = 0, the worst a simulated run can cost.
    EXPECT_GT(b.total, 2.0 * o.penalty) << ObserverName(k);
    EXPECT_TRUE(std::isfinite(b.total));
  }
  // Any stable run is far below P.
  const CostBreakdown stable = EvaluateCost(Short(ObserverKind::kHeso), o);
  ASSERT_EQ(stable.status, CostStatus::kStable);
  EXPECT_LT(stable.total, 1e-3 * o.penalty);
}

TEST(Cost, ObserverDeadbeatAtLargeOmega0Ts) {
  // The discrete design maps −ω0 to e^{−ω0 Ts}: ω0 = 1000 at Ts = 0.01 is a
  // (numerically) deadbeat observer and the linear loop stays stable, so
  // the pre-check must let it through to the simulation.
  Scenario s = Short(ObserverKind::kLeso);
  s.controller.adrc.omega0 = {1000.0, 1000.0, 1000.0};
  const double rho = LinearSpectralRadius(s);
  EXPECT_LT(rho, 1.0);
  EXPECT_TRUE(EvaluateCost(s, CostOptions{}).simulated);
}

TEST(Cost, EarlierFailureCostsMore) {
  // GESO from the paper's start fails its error bound within 2 s
  // (paper_closed_loop_test); a tighter bound makes it fail earlier.
  CostOptions o;
  Scenario loose = Short(ObserverKind::kGeso);
  Scenario tight = loose;
  tight.sim.error_bound = {12.0, 12.0, 1.0};
  const CostBreakdown a = EvaluateCost(loose, o), b = EvaluateCost(tight, o);
  ASSERT_EQ(a.status, CostStatus::kUnstableRun) << a.message;
  ASSERT_EQ(b.status, CostStatus::kUnstableRun) << b.message;
  ASSERT_LT(b.t_fail, a.t_fail);
  EXPECT_GT(b.total, a.total);
  const double T = loose.sim.T;
  EXPECT_DOUBLE_EQ(a.total, o.penalty * (1.0 + (T - a.t_fail) / T));
  EXPECT_DOUBLE_EQ(b.total, o.penalty * (1.0 + (T - b.t_fail) / T));
  EXPECT_GE(a.total, o.penalty);
  EXPECT_LE(b.total, 2.0 * o.penalty);
}

TEST(Cost, LinearPreCheckAgreesWithTheStableRuns) {
  // The paper's shipped gains are linearly stable for every variant.
  for (int k = 0; k < 6; ++k) {
    const double rho = LinearSpectralRadius(Short(static_cast<ObserverKind>(k)));
    EXPECT_LT(rho, 1.0) << ObserverName(static_cast<ObserverKind>(k));
  }
}

TEST(Cost, ConstraintAndBadScenariosAreFinitePenalties) {
  CostOptions o;
  o.min_bandwidth_ratio = 10.0;  // ω0 = 10 < 10 · ωc = 20
  const CostBreakdown c = EvaluateCost(Short(ObserverKind::kLeso), o);
  EXPECT_EQ(c.status, CostStatus::kConstraint);
  EXPECT_GT(c.total, 2.0 * o.penalty);
  o.min_bandwidth_ratio = 0.0;
  Scenario bad = Short(ObserverKind::kLeso);
  bad.sim.Ts = -1.0;
  const CostBreakdown d = EvaluateCost(bad, o);
  EXPECT_EQ(d.status, CostStatus::kInvalid);
  EXPECT_TRUE(std::isfinite(d.total));
  EXPECT_GE(d.total, 2.0 * o.penalty);
  Scenario nan = Short(ObserverKind::kLeso);
  nan.controller.adrc.omega0[0] = std::numeric_limits<double>::quiet_NaN();
  const CostBreakdown n = EvaluateCost(nan, o);
  EXPECT_EQ(n.status, CostStatus::kInvalid) << CostStatusName(n.status) << ": " << n.message;
  EXPECT_FALSE(n.simulated);
  EXPECT_TRUE(std::isfinite(n.total));
  EXPECT_GE(n.total, 2.0 * o.penalty);
  // The same under the bandwidth constraint, whose comparison NaN would
  // slip through (NaN < need is false).
  o.min_bandwidth_ratio = 1.0;
  EXPECT_EQ(EvaluateCost(nan, o).status, CostStatus::kInvalid);
  nan.controller.adrc.omega0[0] = 10.0;
  nan.controller.adrc.omegac[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EvaluateCost(nan, o).status, CostStatus::kInvalid);
}

TEST(Cost, OptionsValidation) {
  CostOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.w_effort = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("w_effort"), std::string::npos) << why;
}

std::vector<Scenario> RobustSet() {
  std::vector<Scenario> set;
  for (int i = 0; i < 5; ++i) {
    Scenario s = Short(ObserverKind::kHeso, 5.0);
    const double scale = 0.8 + 0.1 * i;
    s.plant.m11 = scale * s.nominal.m11;
    s.plant.m22 = scale * s.nominal.m22;
    s.plant.m33 = scale * s.nominal.m33;
    s.noise.std = {0.01, 0.01, 0.001};
    s.noise.seed = 11 + i;
    set.push_back(s);
  }
  return set;
}

TEST(RobustCost, BitIdenticalForAnyThreadCount) {
  const std::vector<Scenario> set = RobustSet();
  CostOptions c;
  RobustCostOptions one, two, three;
  one.threads = 1;
  two.threads = 2;
  three.threads = 3;
  const RobustCost a = EvaluateRobustCost(set, c, one);
  const RobustCost b = EvaluateRobustCost(set, c, two);
  const RobustCost d = EvaluateRobustCost(set, c, three);
  ASSERT_TRUE(a.all_stable());
  EXPECT_EQ(a.value, b.value);  // bit-identical, not near
  EXPECT_EQ(a.value, d.value);
  for (std::size_t i = 0; i < set.size(); ++i)
    EXPECT_EQ(a.scenarios[i].total, b.scenarios[i].total);
  // The scenarios really differ (noise seeds, masses).
  EXPECT_NE(a.scenarios[0].total, a.scenarios[1].total);
}

// P processes in one, for the SPMD hook (analysis/scenario_partition.h):
// part `index` simulates its block; its exchange files that block in `pool`
// and takes every other slot from it, as MPI_Allgatherv would once all
// parts have run. Run in order 0 … P−1, the last part sees every block.
class SequentialPartition final : public ScenarioPartition {
 public:
  SequentialPartition(int parts, int index, std::vector<CostBreakdown>* pool)
      : parts_(parts), index_(index), pool_(pool) {}
  std::pair<int, int> Block(int n) const override { return ContiguousBlock(n, parts_, index_); }
  void Exchange(std::span<CostBreakdown> all) const override {
    const auto [first, end] = Block(static_cast<int>(all.size()));
    for (int s = 0; s < static_cast<int>(all.size()); ++s) {
      if (s >= first && s < end) {
        (*pool_)[s] = all[s];
      } else {
        // Not simulated here: still the default, then the other part's.
        EXPECT_FALSE(all[s].simulated) << s;
        EXPECT_EQ(all[s].total, 0.0) << s;
        all[s] = (*pool_)[s];
      }
    }
  }

 private:
  int parts_, index_;
  std::vector<CostBreakdown>* pool_;
};

TEST(RobustCost, PartitionedEvaluationIsBitIdentical) {
  const std::vector<Scenario> set = RobustSet();
  CostOptions c;
  for (const bool batched : {true, false}) {
    RobustCostOptions o;
    o.aggregate = Aggregate::kCvar;
    o.cvar_alpha = 0.6;
    o.threads = 2;
    o.batched = batched;
    const RobustCost whole = EvaluateRobustCost(set, c, o);
    // 7 parts for 5 scenarios: two parts have nothing to simulate.
    for (const int parts : {1, 2, 3, 7}) {
      std::vector<CostBreakdown> pool(set.size());
      RobustCost last;
      for (int p = 0; p < parts; ++p) {
        const SequentialPartition partition(parts, p, &pool);
        o.partition = &partition;
        last = EvaluateRobustCost(set, c, o);
      }
      o.partition = nullptr;
      EXPECT_EQ(last.value, whole.value) << parts << " parts, batched " << batched;
      for (std::size_t i = 0; i < set.size(); ++i) {
        EXPECT_EQ(last.scenarios[i].total, whole.scenarios[i].total) << i;
        EXPECT_EQ(last.scenarios[i].error, whole.scenarios[i].error) << i;
      }
    }
  }
}

TEST(RobustCost, ContiguousBlocksCoverTheSetInOrder) {
  for (const int n : {0, 1, 5, 64, 1001})
    for (const int parts : {1, 2, 3, 7, 256}) {
      int next = 0;
      for (int p = 0; p < parts; ++p) {
        const auto [first, end] = ContiguousBlock(n, parts, p);
        EXPECT_EQ(first, next) << n << " " << parts << " " << p;
        // Balanced: n / parts, one more for the first n mod parts.
        EXPECT_EQ(end - first, n / parts + (p < n % parts ? 1 : 0));
        next = end;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(RobustCost, Aggregates) {
  const std::vector<double> costs = {4.0, 1.0, 3.0, 2.0};
  RobustCostOptions o;
  o.aggregate = Aggregate::kMean;
  EXPECT_DOUBLE_EQ(AggregateCosts(costs, o), 2.5);
  o.aggregate = Aggregate::kMax;
  EXPECT_DOUBLE_EQ(AggregateCosts(costs, o), 4.0);
  o.aggregate = Aggregate::kCvar;
  o.cvar_alpha = 0.5;  // the worst half
  EXPECT_DOUBLE_EQ(AggregateCosts(costs, o), 3.5);
  o.cvar_alpha = 0.0;  // all: the mean
  EXPECT_DOUBLE_EQ(AggregateCosts(costs, o), 2.5);
  o.cvar_alpha = 0.9;  // ⌈0.4⌉ = 1: the max
  EXPECT_DOUBLE_EQ(AggregateCosts(costs, o), 4.0);
}

}  // namespace
}  // namespace usvtune
