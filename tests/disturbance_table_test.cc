// The tabulated disturbance (core/model/disturbance_table.h,
// core/sim/disturbance_table_cache.h) against the direct evaluation.
//
// The table holds the same values the direct step computes, at the same
// floating-point stage times and from the same carried phasors, and the
// per-stage products are the same expressions: a closed-loop run must give
// the same bits either way. The comparison allows 1e-12 relative (plus
// 1e-300 absolute for exact zeros) only because a build with FMA
// contraction (USVTUNE_NATIVE) may fuse a product in one path and not in
// the other: one rounding of 2⁻⁵³ per operation, which a stable loop of a
// few thousand steps does not amplify to 1e-12.
#include "core/model/disturbance_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/model/disturbance.h"
#include "core/sim/disturbance_table_cache.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"
#include "testing/paper_on_reference.h"

namespace usvtune {
namespace {

struct Recorder {
  std::vector<StepSample> samples;
  void operator()(const StepSample& s) { samples.push_back(s); }
};

// Also asks for τ_w and the true disturbance f, which the simulator then
// computes at every sample (SampleDisturbance: ζ read from the table).
struct DisturbanceRecorder {
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;
  std::vector<StepSample> samples;
  void operator()(const StepSample& s) { samples.push_back(s); }
};

double RelDiff(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

// Runs `s` both ways and returns the largest relative difference over
// every logged state, force and estimate.
double MaxRunDifference(const Scenario& s, bool* same_length) {
  Recorder tab, dir;
  const RunStatus st_tab = Simulator(s, DisturbancePath::kTabulated).Run(tab);
  const RunStatus st_dir = Simulator(s, DisturbancePath::kDirect).Run(dir);
  *same_length = st_tab.samples == st_dir.samples && st_tab.stable == st_dir.stable;
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(tab.samples.size(), dir.samples.size()); ++k) {
    const StepSample &a = tab.samples[k], &b = dir.samples[k];
    for (int i = 0; i < 6; ++i) d = std::max(d, RelDiff(a.x[i], b.x[i]));
    for (int i = 0; i < 3; ++i) {
      d = std::max(d, RelDiff(a.tau_b[i], b.tau_b[i]));
      d = std::max(d, RelDiff(a.f_hat[i], b.f_hat[i]));
    }
  }
  return d;
}

Scenario Base(ObserverKind kind, int substeps) {
  Scenario s = testing::PaperScenarioOnReference(kind);
  s.sim.T = 5.0;
  s.sim.substeps = substeps;
  return s;
}

WaveOptions Waves(int components, std::uint64_t seed) {
  WaveOptions w;
  w.components = components;
  w.seed = seed;
  w.direction_rad = 0.5;
  w.hs_m = 0.08;
  return w;
}

struct Case {
  const char* name;
  std::vector<DisturbanceTerm> terms;
};

std::vector<Case> Cases() {
  SinusoidDisturbance sine;  // eq. (36)-like, two DOFs sharing one ω
  sine.amplitude = {2.0, 1.5, 0.3};
  sine.omega = {1.0, 1.0, 2.5};
  sine.phase = {0.1, 0.7, -0.4};
  PolynomialDisturbance poly;
  poly.d0 = {0.5, -0.2, 0.05};
  poly.d1 = {0.1, 0.05, -0.01};
  poly.d2 = {-0.01, 0.004, 0.001};
  WindOptions wind;
  wind.speed_m_s = 4.0;
  wind.direction_rad = 1.0;
  // More sinusoid groups than Phasors hold: the direct sin/cos branch.
  SinusoidDisturbance many[3];
  for (int g = 0; g < 3; ++g) {
    many[g].amplitude = {0.4, 0.3, 0.05};
    many[g].omega = {0.3 + g, 0.5 + g, 0.7 + g};
  }
  return {
      {"sinusoid", {sine}},
      {"polynomial", {poly}},
      {"regular waves (one component)", {Waves(1, 4)}},
      {"JONSWAP waves", {Waves(50, 2)}},
      {"wind", {wind}},
      {"paper eq. (36)", PaperScenario(ObserverKind::kHeso).disturbances},
      {"waves + wind + sinusoid + polynomial + bias",
       {Waves(50, 3), Waves(20, 5), wind, sine, poly, BiasDisturbance{{1.0, 1.0, 0.5}}}},
      {"nine sinusoid groups", {many[0], many[1], many[2]}},
  };
}

TEST(DisturbanceTableTest, ClosedLoopMatchesDirectEvaluationForEveryDisturbance) {
  for (const Case& c : Cases())
    for (ObserverKind kind : {ObserverKind::kHeso, ObserverKind::kNheso})
      for (int substeps : {1, 3}) {
        Scenario s = Base(kind, substeps);
        s.disturbances = c.terms;
        s.noise.std = {0.01, 0.01, 0.002};
        bool same_length = false;
        const double d = MaxRunDifference(s, &same_length);
        EXPECT_TRUE(same_length) << c.name;
        EXPECT_LE(d, 1e-12) << c.name << ", substeps " << substeps;
      }
}

// The logged τ_w and f of a tabulated run (ζ(t_k) read from the table)
// against the direct run's (every cosine summed): the same bits, up to the
// file's 1e-12 for a build that fuses a product in one path only.
TEST(DisturbanceTableTest, LoggedDisturbanceMatchesDirectEvaluation) {
  for (const Case& c : Cases())
    for (ControllerOptions::Type type :
         {ControllerOptions::Type::kAdrc, ControllerOptions::Type::kPid}) {
      Scenario s = Base(ObserverKind::kHeso, 2);
      s.disturbances = c.terms;
      s.controller.type = type;
      DisturbanceRecorder tab, dir;
      Simulator(s, DisturbancePath::kTabulated).Run(tab);
      Simulator(s, DisturbancePath::kDirect).Run(dir);
      ASSERT_EQ(tab.samples.size(), dir.samples.size()) << c.name;
      double d = 0.0;
      for (std::size_t k = 0; k < tab.samples.size(); ++k)
        for (int i = 0; i < 3; ++i) {
          d = std::max(d, RelDiff(tab.samples[k].tau_w[i], dir.samples[k].tau_w[i]));
          d = std::max(d, RelDiff(tab.samples[k].f[i], dir.samples[k].f[i]));
        }
      EXPECT_LE(d, 1e-12) << c.name;
    }
}

TEST(DisturbanceTableTest, OpenLoopAndPidMatchDirectEvaluation) {
  for (auto type : {ControllerOptions::Type::kOpenLoop, ControllerOptions::Type::kPid}) {
    Scenario s = Base(ObserverKind::kHeso, 2);
    s.controller.type = type;
    s.disturbances = {Waves(50, 2), BiasDisturbance{{1.0, 1.0, 0.5}}};
    bool same_length = false;
    EXPECT_LE(MaxRunDifference(s, &same_length), 1e-12);
    EXPECT_TRUE(same_length);
  }
}

// The table's entries are the time-only force and ζ at the stage times.
// ζ is the same function at the same t: equal bits. The sinusoids come from
// carried phasors, each advance adding ≤ 2 ε (DisturbanceSum::Advance),
// refreshed every 32 steps: ≤ 3 × 32 × 2 ε ≈ 2e-14 relative to the
// amplitude sum, so 1e-13 of it bounds the difference to exact sin/cos.
TEST(DisturbanceTableTest, EntriesAreTheForceAndElevationAtTheStageTimes) {
  SinusoidDisturbance sine;
  sine.amplitude = {2.0, 1.5, 0.3};
  sine.omega = {1.0, 1.3, 2.5};
  PolynomialDisturbance poly;
  poly.d1 = {0.1, 0.05, -0.01};
  const DisturbanceSum sum({sine, poly, Waves(50, 2)});
  const double Ts = 0.01;
  const int substeps = 2;
  const long periods = 500;
  const DisturbanceTable table(sum, Ts, substeps, periods);
  EXPECT_EQ(table.bytes(), DisturbanceTable::Bytes(sum, substeps, periods));
  // 3 stages of 4 doubles per substep, and the 3 of the sample force per
  // period.
  EXPECT_EQ(table.bytes(), std::size_t((periods * substeps * 3 * 4 + periods * 3) * 8));
  const double h = Ts / substeps;
  for (long k = 0; k < periods; k += 37) {
    // The sample force is the direct evaluation at t = k Ts, bit for bit
    // (the simulators log it as τ_w's time-only part).
    const Eigen::Vector3d direct = sum.TimeForce(static_cast<double>(k) * Ts, nullptr);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(table.SampleForce(k)[d], direct[d]) << k;
    for (int i = 0; i < substeps; ++i) {
      const double t0 = static_cast<double>(k) * Ts + i * h;
      const double ts[3] = {t0, t0 + h / 2.0, t0 + h};
      for (int st = 0; st < 3; ++st) {
        const double* e = table.Stage(k * substeps + i, st);
        const Eigen::Vector3d exact = sum.TimeForce(ts[st], nullptr);
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(e[d], exact[d], 1e-13 * 4.0) << k;
        EXPECT_EQ(e[3], sum.wave(0).Elevation(ts[st]));
      }
    }
  }
}

TEST(DisturbanceTableTest, CacheSharesEqualScenariosOnlyAndSkipsStaticOnes) {
  ClearDisturbanceTableCache();
  Scenario a = Base(ObserverKind::kHeso, 1);
  a.disturbances = {Waves(50, 2)};
  const SharedDisturbance sa = SharedDisturbanceFor(a);
  const auto ta = sa.table;
  ASSERT_NE(ta, nullptr);
  ASSERT_NE(sa.sum, nullptr);
  // Other gains, same disturbance and grid: the same table.
  Scenario gains = a;
  gains.controller.adrc.omega0 = {30.0, 30.0, 30.0};
  EXPECT_EQ(SharedDisturbanceFor(gains).table, ta);
  EXPECT_EQ(SharedDisturbanceFor(gains).sum, sa.sum);
  // Any change of what the table depends on: another table.
  Scenario seed = a, horizon = a, step = a, sub = a, height = a;
  std::get<WaveOptions>(seed.disturbances[0]).seed = 3;
  horizon.sim.T = 4.0;
  step.sim.Ts = 0.005;
  sub.sim.substeps = 2;
  std::get<WaveOptions>(height.disturbances[0]).hs_m = 0.0801;
  for (const Scenario* s : {&seed, &horizon, &step, &sub, &height}) {
    const auto t = SharedDisturbanceFor(*s).table;
    ASSERT_NE(t, nullptr);
    EXPECT_NE(t, ta);
    EXPECT_EQ(t->periods(), s->sim.steps());
    EXPECT_EQ(t->substeps(), s->sim.substeps);
  }
  // A bias (or nothing) depends on no time: nothing to tabulate.
  Scenario bias = a;
  bias.disturbances = {BiasDisturbance{{1.0, 0.0, 0.0}}};
  const SharedDisturbance sb = SharedDisturbanceFor(bias);
  EXPECT_EQ(sb.table, nullptr);
  ASSERT_NE(sb.sum, nullptr);
  EXPECT_FALSE(sb.sum->time_dependent());
  // Above the cap: the direct path.
  Scenario huge = a;
  huge.sim.T = 1e5;
  EXPECT_GT(DisturbanceTable::Bytes(*sa.sum, 1, huge.sim.steps()), kMaxDisturbanceTableBytes);
  EXPECT_EQ(SharedDisturbanceFor(huge).table, nullptr);
}

// A wave train's ζ is computed once per (draw, grid) and copied into every
// table that has that train (SharedDisturbanceFor): each cached table must
// hold, bit for bit, what a table built from scratch for its own scenario
// holds. The scenarios share or differ in one thing each: the wind or the
// direction (same ζ, other forces), or one field of the draw (another ζ),
// in an order in which a key missing a draw field would hand over the
// previous train's ζ and fail the comparison.
TEST(DisturbanceTableTest, SharedWaveElevationsGiveTheTablesBitForBit) {
  ClearDisturbanceTableCache();
  WindOptions wind;
  wind.speed_m_s = 6.0;
  SinusoidDisturbance sine;
  sine.amplitude = {1.0, 0.5, 0.1};
  sine.omega = {0.8, 0.8, 1.1};
  std::vector<std::vector<DisturbanceTerm>> lists = {
      {Waves(50, 2)}, {wind, Waves(50, 2)}, {Waves(50, 2), sine, Waves(20, 5)}};
  WaveOptions direction = Waves(50, 2), seed = Waves(50, 2), height = Waves(50, 2),
              period = Waves(50, 2), peak = Waves(50, 2), count = Waves(50, 2);
  direction.direction_rad = 1.2;
  seed.seed = 9;
  height.hs_m = 0.081;
  period.tp_s *= 1.01;
  peak.gamma = 2.0;
  count.components = 49;
  for (const WaveOptions& w : {direction, seed, height, period, peak, count})
    lists.push_back({wind, w});
  for (const std::vector<DisturbanceTerm>& terms : lists) {
    Scenario s = Base(ObserverKind::kHeso, 2);
    s.disturbances = terms;
    const SharedDisturbance shared = SharedDisturbanceFor(s);
    ASSERT_NE(shared.table, nullptr);
    const DisturbanceTable fresh(*shared.sum, s.sim.Ts, s.sim.substeps, s.sim.steps());
    const int stride = DisturbanceTable::Stride(*shared.sum);
    long differing = 0;
    for (long j = 0; j < s.sim.steps() * s.sim.substeps; ++j)
      for (int st = 0; st < 3; ++st)
        for (int c = 0; c < stride; ++c)
          differing += std::bit_cast<std::uint64_t>(shared.table->Stage(j, st)[c]) !=
                       std::bit_cast<std::uint64_t>(fresh.Stage(j, st)[c]);
    EXPECT_EQ(differing, 0) << terms.size() << " terms";
  }
}

}  // namespace
}  // namespace usvtune
