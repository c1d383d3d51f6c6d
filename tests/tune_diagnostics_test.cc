// Search diagnostics of the tuner (optimizers/tuning/bound_flags.h,
// tuner.h's history, equations.md §12): a box that excludes the optimum
// leaves the result on its bound and flags it, an interior optimum is not
// flagged; the convergence history is the running minimum of the costs
// evaluated and is the same for the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "optimizers/tuning/bound_flags.h"
#include "optimizers/tuning/gain_space.h"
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

}  // namespace
}  // namespace usvtune
