// The search (optimizers/tuning/tuner.h, equations.md §12): it finds a known minimum, is
// reproducible by seed, stops cleanly and keeps its best point; and on the
// paper scenario (short horizon, small budget) it lowers the cost of every
// variant from the shipped gains.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "core/sim/cost.h"
#include "core/sim/paper_scenario.h"
#include "optimizers/tuning/gain_space.h"
#include "optimizers/tuning/nlopt_algorithms.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune {
namespace {

// A shifted quadratic in log space: minimum 0.25 at c, inside the box.
const std::vector<double> kCenter = {1.3, -0.4, 0.6};
double Quadratic(const std::vector<double>& x) {
  double f = 0.25;
  for (std::size_t i = 0; i < x.size(); ++i)
    f += (i + 1.0) * (x[i] - kCenter[i]) * (x[i] - kCenter[i]);
  return f;
}
const std::vector<double> kLo = {0.0, -1.0, -1.0}, kHi = {2.0, 1.0, 1.0};
const std::vector<double> kStart = {0.2, 0.8, -0.9};

TEST(Tuner, FindsTheMinimumOfAShiftedQuadratic) {
  for (const char* global : {"GN_DIRECT_L", "GN_CRS2_LM", "G_MLSL_LDS"}) {
    for (const char* local : {"LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA"}) {
      TunerOptions o;
      o.global_algorithm = global;
      o.global_evaluations = 200;
      o.local_algorithm = local;
      o.local_evaluations = 400;
      o.local_xtol_rel = 1e-8;
      const TuneSummary s = Tune(Quadratic, kLo, kHi, kStart, o);
      // xtol_rel 1e-8 on |x| ≤ 2 gives x to ~1e-7; allow 1e-4 for the
      // simplex methods' looser stopping, i.e. f − f* ≤ 3 · 1e-8.
      for (std::size_t i = 0; i < 3; ++i)
        EXPECT_NEAR(s.x[i], kCenter[i], 1e-4) << global << " + " << local << " [" << i << "]";
      EXPECT_NEAR(s.cost, 0.25, 3 * 3e-8) << global << " + " << local;
      EXPECT_LE(s.evaluations, 1 + 200 + 400);
      EXPECT_NE(s.status, TuneSummary::Status::kFailure) << s.BriefReport();
    }
  }
}

TEST(Tuner, SameSeedSameResult) {
  TunerOptions o;
  o.global_algorithm = "GN_CRS2_LM";  // stochastic: depends on nlopt::srand
  o.global_evaluations = 60;
  o.local_evaluations = 0;
  o.seed = 7;
  const TuneSummary a = Tune(Quadratic, kLo, kHi, kStart, o);
  const TuneSummary b = Tune(Quadratic, kLo, kHi, kStart, o);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.cost, b.cost);
  o.seed = 8;
  const TuneSummary c = Tune(Quadratic, kLo, kHi, kStart, o);
  EXPECT_NE(a.x, c.x);  // the seed really is used
}

TEST(Tuner, StopKeepsTheBestPoint) {
  std::atomic<bool> stop{false};
  long calls = 0;
  const CostFunction f = [&](const std::vector<double>& x) {
    if (++calls == 25) stop = true;  // as a SIGINT handler would
    return Quadratic(x);
  };
  TunerOptions o;
  o.global_evaluations = 1000;
  o.stop = &stop;
  const TuneSummary s = Tune(f, kLo, kHi, kStart, o);
  EXPECT_EQ(s.status, TuneSummary::Status::kInterrupted);
  EXPECT_EQ(s.evaluations, 25);
  EXPECT_EQ(calls, 25);
  ASSERT_EQ(s.x.size(), 3u);
  EXPECT_EQ(s.cost, Quadratic(s.x));
  EXPECT_LE(s.cost, Quadratic(kStart));
}

TEST(Tuner, TimeLimitStops) {
  TunerOptions o;
  o.global_evaluations = 1000000;
  o.max_time_s = 0.05;
  const CostFunction slow = [](const std::vector<double>& x) {
    volatile double s = 0;
    for (int i = 0; i < 20000; ++i) s = s + 1e-9 * i;
    return Quadratic(x) + s * 0.0;
  };
  const TuneSummary s = Tune(slow, kLo, kHi, kStart, o);
  EXPECT_EQ(s.status, TuneSummary::Status::kTimeLimit);
  EXPECT_LT(s.evaluations, 1000000);
}

TEST(Tuner, BadOptionsAndBoundsThrowWithTheNames) {
  TunerOptions o;
  o.global_algorithm = "GN_NOPE";
  try {
    Tune(Quadratic, kLo, kHi, kStart, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GN_NOPE"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GN_DIRECT_L"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Tune(Quadratic, {1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}, {1.0, 0.0, 0.0}, TunerOptions{}),
               std::invalid_argument);
  EXPECT_FALSE(FindLocalAlgorithm("GN_DIRECT_L"));
  EXPECT_TRUE(FindGlobalAlgorithm("GN_ISRES"));
}

TEST(GainSpace, DecodesLog10PerChannel) {
  GainSpaceOptions o;
  o.per_channel = true;
  const GainSpace h(ObserverKind::kNheso, o);
  EXPECT_EQ(h.dimension(), 9);
  const Gains g = h.Decode({1, 0, -1, 2, 0.5, 0, 0, 1, 0.3});
  EXPECT_DOUBLE_EQ(g.omega0[0], 10.0);
  EXPECT_DOUBLE_EQ(g.omegac[0], 1.0);
  EXPECT_DOUBLE_EQ(g.omegad[0], 0.1);
  EXPECT_DOUBLE_EQ(g.omega0[1], 100.0);
  EXPECT_DOUBLE_EQ(g.omegac[2], 10.0);
  EXPECT_EQ(GainSpace(ObserverKind::kLeso, GainSpaceOptions{}).dimension(), 2);
  GainSpaceOptions bad;
  bad.omegac = {5.0, 5.0};
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("omegac"), std::string::npos) << why;
}

// The paper scenario over 10 s (the 10 m sway transient and two periods of
// the disturbance): a small budget lowers the cost for every variant. For
// GESO, NGESO and NHESO the shipped gains are unstable from this start
// (paper_closed_loop_test), so their default cost is the penalty.
TEST(Tuner, PaperScenarioSmallBudgetLowersEveryVariantsCost) {
  CostOptions cost;
  cost.criterion = ErrorCriterion::kItae;
  for (int k = 0; k < 6; ++k) {
    const ObserverKind kind = static_cast<ObserverKind>(k);
    Scenario base = PaperScenario(kind);
    base.sim.T = 10.0;
    const GainSpace space(kind, GainSpaceOptions{});
    const CostFunction f = [&](const std::vector<double>& x) {
      Scenario s = base;
      space.Apply(space.Decode(x), &s);
      return EvaluateCost(s, cost).total;
    };
    const double before = EvaluateCost(base, cost).total;
    TunerOptions o;
    o.global_evaluations = 40;
    o.local_evaluations = 20;
    const TuneSummary s =
        Tune(f, space.lower(), space.upper(), space.Encode(base.controller.adrc), o);
    EXPECT_LT(s.cost, before) << ObserverName(kind) << ": " << s.BriefReport();
    // The tuned gains are a stable run, not a smaller penalty.
    EXPECT_LT(s.cost, cost.penalty) << ObserverName(kind);
    Scenario tuned = base;
    space.Apply(space.Decode(s.x), &tuned);
    EXPECT_EQ(EvaluateCost(tuned, cost).total, s.cost) << ObserverName(kind);
  }
}

}  // namespace
}  // namespace usvtune
