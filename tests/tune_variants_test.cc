// Tuning a list of variants (optimizers/tuning/tune_variants.h, equations.md
// §12): on a short two-scenario set, every variant ends no worse than its
// baseline at the start gains and reports the cost of the gains it
// returns; a stop ends the list with the best point so far; and a time
// limit is shared so that the shares add up to it.
#include "optimizers/tuning/tune_variants.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"

namespace usvtune {
namespace {

constexpr ObserverKind kAll[] = {ObserverKind::kLeso,  ObserverKind::kGeso,  ObserverKind::kHeso,
                                 ObserverKind::kNleso, ObserverKind::kNgeso, ObserverKind::kNheso};

// The paper scenario over 10 s (the sway transient and two periods of the
// disturbance), and the same with measurement noise: a robust set of two.
std::vector<Scenario> ShortSet() {
  Scenario a = PaperScenario();
  a.sim.T = 10.0;
  Scenario b = a;
  b.noise.std = {0.01, 0.01, 0.002};
  b.noise.seed = 2;
  return {a, b};
}

TuneVariantsOptions SmallBudget(std::vector<ControllerVariant> variants) {
  TuneVariantsOptions o;
  o.variants = std::move(variants);
  o.cost.criterion = ErrorCriterion::kItae;
  o.tuner.global_evaluations = 20;
  o.tuner.local_evaluations = 10;
  o.steady_start_s = 5.0;
  return o;
}

// Gains whose log10 is exact, so that the start point the search
// evaluates is the baseline's gains bit for bit.
AdrcOptions ExactStart() {
  AdrcOptions a;
  a.omega0 = {10.0, 10.0, 10.0};
  a.omegac = {1.0, 1.0, 1.0};
  a.omegad = {{{1.0}, {1.0}, {1.0}}};
  return a;
}

TEST(TuneVariants, EveryVariantEndsNoWorseThanItsBaseline) {
  const std::vector<Scenario> set = ShortSet();
  TuneVariantsOptions o = SmallBudget({std::begin(kAll), std::end(kAll)});
  std::vector<ControllerVariant> begun, ended;
  o.begin = [&](ControllerVariant v) { begun.push_back(v); };
  o.end = [&](ControllerVariant v, const TuneSummary&) { ended.push_back(v); };
  const TuneVariantsSummary s = TuneVariants(set, PaperScenario().controller.adrc, o);

  ASSERT_EQ(s.variants.size(), 6u) << s.BriefReport();
  EXPECT_FALSE(s.interrupted);
  EXPECT_EQ(begun, o.variants);
  EXPECT_EQ(ended, o.variants);
  const GainSpaceOptions box;
  for (std::size_t i = 0; i < s.variants.size(); ++i) {
    const TunedVariant& r = s.variants[i];
    const char* name = r.variant.name();
    EXPECT_EQ(r.variant, o.variants[i]);
    EXPECT_LE(r.cost.value, r.baseline_cost) << name << ": " << r.search.BriefReport();
    // The cost reported is that of the gains reported, on every scenario.
    EXPECT_EQ(r.cost.value, r.search.cost) << name;
    ASSERT_EQ(r.cost.scenarios.size(), set.size()) << name;
    EXPECT_EQ(r.has_omegad, r.variant.has_omegad()) << name;
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(r.gains.omega0[c], box.omega0.lo * (1 - 1e-12)) << name;
      EXPECT_LE(r.gains.omega0[c], box.omega0.hi * (1 + 1e-12)) << name;
      EXPECT_GE(r.gains.omegac[c], box.omegac.lo * (1 - 1e-12)) << name;
      EXPECT_LE(r.gains.omegac[c], box.omegac.hi * (1 + 1e-12)) << name;
    }
    // The metrics are of the first scenario's run at the tuned gains.
    EXPECT_EQ(r.metrics.steady_start, o.steady_start_s) << name;
    if (r.cost.all_stable()) {
      for (const ChannelMetrics& m : r.metrics.channel)
        EXPECT_TRUE(std::isfinite(m.max_steady_error)) << name;
    }
    // No time limit: no share, and the budget (or convergence) ends the search.
    EXPECT_EQ(r.time_budget_s, 0.0) << name;
    EXPECT_TRUE(r.search.status == TuneSummary::Status::kBudget ||
                r.search.status == TuneSummary::Status::kConverged)
        << name << ": " << r.search.BriefReport();
  }
  const TunedVariant* best = s.best();
  ASSERT_NE(best, nullptr);
  for (const TunedVariant& r : s.variants) EXPECT_LE(best->cost.value, r.cost.value);
  EXPECT_NE(s.BriefReport().find(best->variant.name()), std::string::npos) << s.BriefReport();
}

TEST(TuneVariants, SetStopFlagReturnsTheStartPointInterrupted) {
  const std::vector<Scenario> set = ShortSet();
  std::atomic<bool> stop{true};
  TuneVariantsOptions o = SmallBudget({ObserverKind::kHeso, ObserverKind::kLeso});
  o.stop = &stop;
  const AdrcOptions start = ExactStart();
  const TuneVariantsSummary s = TuneVariants(set, start, o);

  EXPECT_TRUE(s.interrupted);
  ASSERT_EQ(s.variants.size(), 1u) << "a stop ends the list";
  const TunedVariant& r = s.variants[0];
  EXPECT_EQ(r.search.status, TuneSummary::Status::kInterrupted) << r.search.BriefReport();
  EXPECT_EQ(r.search.evaluations, 1);
  const GainSpace space(ObserverKind::kHeso, o.gains);
  EXPECT_EQ(r.search.x, space.Encode(start));
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(r.gains.omega0[c], start.omega0[c]);
    EXPECT_EQ(r.gains.omegac[c], start.omegac[c]);
    EXPECT_EQ(r.gains.omegad[c], start.omegad[c][0]);
  }
  EXPECT_EQ(r.cost.value, r.baseline_cost);
  EXPECT_NE(s.BriefReport().find("interrupted"), std::string::npos) << s.BriefReport();
}

TEST(TuneVariants, StopDuringAVariantEndsTheListAfterIt) {
  const std::vector<Scenario> set = ShortSet();
  std::atomic<bool> stop{false};
  TuneVariantsOptions o =
      SmallBudget({ObserverKind::kLeso, ObserverKind::kGeso, ObserverKind::kHeso});
  o.stop = &stop;
  int begun = 0;
  o.begin = [&](ControllerVariant) { ++begun; };
  // As a SIGINT handler would, a few evaluations into the second variant.
  o.progress = [&](const TuneProgress& p) {
    if (begun == 2 && p.evaluations == 5) stop = true;
  };
  const TuneVariantsSummary s = TuneVariants(set, PaperScenario().controller.adrc, o);

  EXPECT_TRUE(s.interrupted);
  ASSERT_EQ(s.variants.size(), 2u);
  EXPECT_NE(s.variants[0].search.status, TuneSummary::Status::kInterrupted);
  EXPECT_EQ(s.variants[1].search.status, TuneSummary::Status::kInterrupted);
  EXPECT_EQ(s.variants[1].search.evaluations, 5);
  EXPECT_LE(s.variants[1].cost.value, s.variants[1].baseline_cost);
}

TEST(TimeBudgetShare, SharesSumToTheTotal) {
  for (std::size_t n = 1; n <= 6; ++n) {
    const double total = 3.7;
    // Each variant uses its whole share: the shares are equal and add up.
    double used = 0.0;
    for (std::size_t v = 0; v < n; ++v) {
      const double share = TimeBudgetShare(total, used, n - v);
      EXPECT_NEAR(share, total / n, 1e-12 * total) << "n = " << n << ", v = " << v;
      used += share;
    }
    EXPECT_NEAR(used, total, 1e-12 * total) << "n = " << n;
    // A variant that stops early leaves its time to the others; the
    // shares handed out then still add up to the total.
    used = 0.0;
    double handed_out = 0.0;
    for (std::size_t v = 0; v < n; ++v) {
      const double share = TimeBudgetShare(total, used, n - v);
      const double spent = (v % 2 == 0) ? 0.25 * share : share;
      if (v + 1 < n)
        handed_out += spent;
      else
        handed_out += share;
      used += spent;
    }
    EXPECT_NEAR(handed_out, total, 1e-12 * total) << "n = " << n;
  }
  EXPECT_EQ(TimeBudgetShare(0.0, 1.0, 3), 0.0);   // no limit
  EXPECT_EQ(TimeBudgetShare(1.0, 5.0, 2), 1e-3);  // overrun: still the start point
}

TEST(TuneVariants, TimeLimitIsSharedAmongTheVariantsLeft) {
  const std::vector<Scenario> set = ShortSet();
  TuneVariantsOptions o =
      SmallBudget({ObserverKind::kLeso, ObserverKind::kHeso, ObserverKind::kNleso});
  o.tuner.global_evaluations = 1000000;  // only the time limit ends a search
  o.max_time_s = 0.6;
  const TuneVariantsSummary s = TuneVariants(set, PaperScenario().controller.adrc, o);

  ASSERT_EQ(s.variants.size(), 3u);
  double searched = 0.0, shares = 0.0;
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const TunedVariant& r = s.variants[v];
    EXPECT_EQ(r.search.status, TuneSummary::Status::kTimeLimit) << r.search.BriefReport();
    EXPECT_GE(r.search.wall_time_s, r.time_budget_s);
    // What the earlier variants used (their searches, at least) is not
    // shared again.
    EXPECT_LE(r.time_budget_s, (o.max_time_s - searched) / (3 - v) + 1e-12) << "v = " << v;
    EXPECT_LE(r.cost.value, r.baseline_cost);
    searched += r.search.wall_time_s;
    shares += r.time_budget_s;
  }
  EXPECT_LE(shares, o.max_time_s + 1e-12);
}

TEST(TuneVariants, InvalidOptionsThrowWithTheField) {
  const std::vector<Scenario> set = ShortSet();
  TuneVariantsOptions o = SmallBudget({});
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("variants"), std::string::npos) << why;
  EXPECT_THROW(TuneVariants(set, ExactStart(), o), std::invalid_argument);

  o = SmallBudget({ObserverKind::kLeso});
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.max_time_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_time_s = -1"), std::string::npos) << why;

  o = SmallBudget({ObserverKind::kLeso});
  o.tuner.global_algorithm = "GN_NOPE";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("GN_NOPE"), std::string::npos) << why;

  o = SmallBudget({ObserverKind::kLeso});
  EXPECT_THROW(TuneVariants({}, ExactStart(), o), std::invalid_argument);
}

}  // namespace
}  // namespace usvtune
