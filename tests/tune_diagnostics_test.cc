// Search diagnostics of the tuner (optimizers/tuning/bound_flags.h,
// tuner.h's history, equations.md §12): a box that excludes the optimum
// leaves the result on its bound and flags it, an interior optimum is not
// flagged; the convergence history is the running minimum of the costs
// evaluated and is the same for the same seed; the loop margins of a
// scenario use its κ = m̂/m; the margin penalty (margin_constraint.h) lies
// between feasible and unstable costs and grows with the deficit, and a
// constrained tune meets its constraint at a higher cost.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "optimizers/tuning/bound_flags.h"
#include "optimizers/tuning/gain_space.h"
#include "optimizers/tuning/margin_constraint.h"
#include "optimizers/tuning/scenario_margins.h"
#include "optimizers/tuning/tune_variants.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune {
namespace {

// A bowl in log10 gains with its minimum at `centre`.
CostFunction Bowl(std::vector<double> centre) {
  return [centre](const std::vector<double>& x) {
    double f = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) f += (x[i] - centre[i]) * (x[i] - centre[i]);
    return 1.0 + f;
  };
}

TunerOptions SmallSearch() {
  TunerOptions t;
  t.global_evaluations = 60;
  t.local_evaluations = 60;
  return t;
}

TuneSummary TuneBowl(const GainSpace& space, const std::vector<double>& centre) {
  const std::vector<double> lo = space.lower(), hi = space.upper();
  std::vector<double> x0(lo.size());
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = 0.5 * (lo[i] + hi[i]);
  return Tune(Bowl(centre), lo, hi, x0, SmallSearch());
}

TEST(BoundFlags, AnOptimumOutsideTheBoxIsFlagged) {
  const GainSpace space(ObserverKind::kHeso, GainSpaceOptions{});
  // ω0 = 10 inside [1, 100]; ωc = 100 above [0.1, 10]; ωd = 0.01 below [0.1, 10].
  const TuneSummary s = TuneBowl(space, {1.0, 2.0, -2.0});
  const std::vector<BoundHit> hits = FindBoundHits(space, s.x);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits[0].Label(), "omegac (upper)");
  EXPECT_NEAR(hits[0].value, 10.0, 10.0 * std::log(10.0) * 2e-3);
  EXPECT_EQ(hits[1].Label(), "omegad (lower)");
  EXPECT_EQ(hits[1].Warning(),
            "omegad = 0.1 is on its lower search bound [0.1, 10]; widen tune.bounds.omegad");
}

TEST(BoundFlags, AnInteriorOptimumIsNot) {
  const GainSpace space(ObserverKind::kLeso, GainSpaceOptions{});
  const TuneSummary s = TuneBowl(space, {1.3, 0.2});
  EXPECT_NEAR(s.x[0], 1.3, 1e-2);
  EXPECT_TRUE(FindBoundHits(space, s.x).empty());
}

TEST(BoundFlags, PerChannelNamesTheChannelAndUsesTheLogRangeTolerance) {
  GainSpaceOptions o;
  o.per_channel = true;
  const GainSpace space(ObserverKind::kLeso, o);
  std::vector<double> x = {1.0, 0.0, 1.0, 0.0, 1.0, 0.0};
  // log10 range of ω0 is 2: 1e-3 of it is 2e-3 from the bound.
  x[2] = 2.0 - 1.9e-3;   // ω0 of y: inside the tolerance of the upper bound
  x[5] = -1.0 + 2.1e-3;  // ωc of ψ: just outside it
  const std::vector<BoundHit> hits = FindBoundHits(space, x);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].Label(), "omega0.y (upper)");
  EXPECT_NE(hits[0].Warning().find("widen tune.bounds.omega0"), std::string::npos);
}

TEST(TuneHistory, IsTheRunningMinimumAtEachImprovement) {
  const GainSpace space(ObserverKind::kLeso, GainSpaceOptions{});
  std::vector<double> costs;
  const CostFunction bowl = Bowl({1.3, 0.2});
  const CostFunction recorded = [&](const std::vector<double>& x) {
    costs.push_back(bowl(x));
    return costs.back();
  };
  const std::vector<double> lo = space.lower(), hi = space.upper();
  const TuneSummary s = Tune(recorded, lo, hi, {0.0, 0.0}, SmallSearch());
  ASSERT_FALSE(s.history.empty());
  EXPECT_EQ(s.history.front().first, 1);  // the start
  EXPECT_EQ(s.history.back().second, s.cost);
  // Each entry is the running minimum at its index, and the minimum
  // changes only at the recorded indices.
  double best = INFINITY;
  std::size_t h = 0;
  for (std::size_t k = 0; k < costs.size(); ++k) {
    if (costs[k] < best) {
      best = costs[k];
      ASSERT_LT(h, s.history.size());
      EXPECT_EQ(s.history[h].first, static_cast<long>(k + 1));
      EXPECT_EQ(s.history[h].second, best);
      ++h;
    }
  }
  EXPECT_EQ(h, s.history.size());
}

TEST(TuneHistory, SameSeedSameHistory) {
  const GainSpace space(ObserverKind::kLeso, GainSpaceOptions{});
  TunerOptions t = SmallSearch();
  t.global_algorithm = "GN_CRS2_LM";
  t.seed = 7;
  const auto run = [&] {
    return Tune(Bowl({1.3, 0.2}), space.lower(), space.upper(), {0.0, 0.0}, t).history;
  };
  EXPECT_EQ(run(), run());
}

// κ = m̂_ii / m_ii (1/1.2 in the paper scenario), and the upper gain
// margin is where it sits: the loop gain ×10^(GM/20) is the stability
// boundary, so just below it the closed loop is stable and just above not.
TEST(ScenarioMargins, KappaIsTheMassRatioAndTheGainMarginIsTheStabilityBoundary) {
  const Scenario s = PaperScenario(ObserverKind::kLeso);
  for (int i = 0; i < 3; ++i) {
    ChannelLoop l = ScenarioChannelLoop(s, i);
    EXPECT_NEAR(l.kappa, 1.0 / 1.2, 1e-12) << i;
    const LoopMargins m = l.Analyze();
    ASSERT_TRUE(m.closed_loop_stable);
    ASSERT_TRUE(std::isfinite(m.gain_margin_db));
    EXPECT_LT(l.SpectralRadius(), 1.0);
    const double k = std::pow(10.0, m.gain_margin_db / 20.0), kappa = l.kappa;
    // The margin is found by bisection on a 4000-point grid: 1e-3 in gain
    // is far above its error.
    l.kappa = kappa * k * (1.0 - 1e-3);
    EXPECT_LT(l.SpectralRadius(), 1.0) << i;
    l.kappa = kappa * k * (1.0 + 1e-3);
    EXPECT_GT(l.SpectralRadius(), 1.0) << i;
  }
}

LoopMargins Margins(double pm_deg, double gm_db, double gm_lo_db) {
  LoopMargins m;
  m.closed_loop_stable = true;
  m.phase_margin_deg = pm_deg;
  m.gain_margin_db = gm_db;
  m.gain_reduction_margin_db = gm_lo_db;
  return m;
}

TEST(MarginConstraint, DeficitIsTheLargestRelativeShortfall) {
  const MarginConstraints c{30.0, 6.0};
  const LoopMargins ok = Margins(45.0, 10.0, -8.0);
  EXPECT_EQ(MarginDeficit(std::vector<LoopMargins>{ok, ok, ok}, c), 0.0);
  // PM 24 of 30: 0.2; the lower GM −4.5 of 6: 0.25 (the larger).
  const std::vector<LoopMargins> short_ = {ok, Margins(24.0, 10.0, -8.0), Margins(45, 10, -4.5)};
  EXPECT_NEAR(MarginDeficit(short_, c), 0.25, 1e-15);
  EXPECT_NEAR(MarginDeficit(short_, MarginConstraints{30.0, 0.0}), 0.2, 1e-15);
  LoopMargins no_crossover = ok;
  no_crossover.phase_margin_deg = NAN;
  EXPECT_EQ(MarginDeficit(std::vector<LoopMargins>{no_crossover}, c), 1.0);  // as PM = 0
  LoopMargins unstable = ok;
  unstable.closed_loop_stable = false;
  EXPECT_TRUE(std::isinf(MarginDeficit(std::vector<LoopMargins>{unstable}, c)));
}

TEST(MarginConstraint, PenaltyIsMonotoneBetweenHalfPAndP) {
  const double P = 1e6;
  double last = 0.0;
  for (double d = 1e-6; d < 1e6; d *= 1.7) {
    const double j = MarginPenalty(d, P);
    EXPECT_GT(j, last) << d;  // strictly growing with the deficit
    EXPECT_GE(j, 0.5 * P);    // above any stable run (< P/2)
    EXPECT_LT(j, P);          // below any unstable one (>= P)
    last = j;
  }
  EXPECT_EQ(MarginPenalty(INFINITY, P), P);
}

TuneVariantsOptions ShortTune(ObserverKind v) {
  TuneVariantsOptions o;
  o.variants = {v};
  o.cost.criterion = ErrorCriterion::kItae;
  o.tuner.global_evaluations = 40;
  o.tuner.local_evaluations = 30;
  o.steady_start_s = 5.0;
  return o;
}

// A phase margin 10° above the unconstrained optimum's: the constrained
// tune ends feasible (to the constraint exactly: the penalty is applied for
// any d > 0) and its cost J, without the penalty, is higher.
TEST(MarginConstraint, ConstrainedTuneMeetsItAtAHigherCost) {
  Scenario s = PaperScenario(ObserverKind::kLeso);
  s.sim.T = 10.0;
  const std::vector<Scenario> set = {s};
  AdrcOptions start = s.controller.adrc;
  start.omegac = {1.0, 1.0, 1.0};  // a feasible start: PM is larger at low ωc
  TuneVariantsOptions o = ShortTune(ObserverKind::kLeso);
  const TunedVariant free = TuneVariants(set, start, o).variants.at(0);
  double pm_free = INFINITY;
  for (const LoopMargins& m : free.margins) pm_free = std::min(pm_free, m.phase_margin_deg);
  o.constraints.min_phase_margin_deg = pm_free + 10.0;
  const TunedVariant bound = TuneVariants(set, start, o).variants.at(0);
  ASSERT_TRUE(bound.constraints_met) << "PM_min " << o.constraints.min_phase_margin_deg;
  for (const LoopMargins& m : bound.margins)
    EXPECT_GE(m.phase_margin_deg, o.constraints.min_phase_margin_deg);
  EXPECT_GT(bound.cost.value, free.cost.value);
  EXPECT_LT(bound.search.cost, 0.5 * o.cost.penalty);  // the search's best is feasible
}

}  // namespace
}  // namespace usvtune
