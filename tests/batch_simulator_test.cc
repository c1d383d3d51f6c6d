// The batched simulator (core/sim/batch_simulator.h) against the scalar
// Simulator, lane by lane.
//
// Tolerance: a lane performs the scalar run's IEEE operations in the same
// order (the runtime controller's code on Lanes, the vessel model's template,
// the same RK4 and carried-heading sequence, the same table entries), so
// with one set of compiler flags the numbers are equal bit for bit. The
// 1e-12 relative bound (of each quantity's largest magnitude over the run)
// is what the issue asks; it leaves room only for a compiler that contracts
// a*b + c into an FMA in one path and not the other (≤ 1 ulp, 1.1e-16, per
// operation, which a contracting closed loop keeps near that size), and it
// fails on any real difference in the step (a wrong stage time, a missed
// noise draw or a skipped limit move results by 1e-6 or more).
#include "core/sim/batch_simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/robust_cost.h"
#include "core/sim/batch_cost.h"
#include "core/sim/cost.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"
#include "testing/variant_forms.h"

namespace usvtune {
namespace {

constexpr int K = kDefaultLanes;
using L = Lanes<K>;

// The logged quantities of one period of one run, with τ_w and the true
// total disturbance f that the bench logs (computed by both simulators only
// for sinks that ask: the recording sinks below do).
constexpr int kQuantities = 6 + 3 * 7;  // x, τ, U_applied, p̂, v̂, f̂, τ_w, f
using Row = std::array<double, kQuantities>;

Row FromScalar(const StepSample& s) {
  Row r{};
  for (int i = 0; i < 6; ++i) r[i] = s.x[i];
  for (int i = 0; i < 3; ++i) {
    r[6 + i] = s.tau_b[i];
    r[9 + i] = s.u_applied[i];
    r[12 + i] = s.p_hat[i];
    r[15 + i] = s.v_hat[i];
    r[18 + i] = s.f_hat[i];
    r[21 + i] = s.tau_w[i];
    r[24 + i] = s.f[i];
  }
  return r;
}

Row FromLane(const BatchSample<K>& s, int l) {
  Row r{};
  for (int i = 0; i < 6; ++i) r[i] = s.x[i][l];
  for (int i = 0; i < 3; ++i) {
    r[6 + i] = s.tau_b[i][l];
    r[9 + i] = s.u_applied[i][l];
    r[12 + i] = s.p_hat[i][l];
    r[15 + i] = s.v_hat[i][l];
    r[18 + i] = s.f_hat[i][l];
    r[21 + i] = s.tau_w[i][l];
    r[24 + i] = s.f[i][l];
  }
  return r;
}

// The rows of a scalar run, asking for τ_w and f as the bench does.
struct ScalarRecorder {
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;
  std::vector<Row>* rows;
  void operator()(const StepSample& s) const { rows->push_back(FromScalar(s)); }
};

struct ScalarRun {
  std::vector<Row> rows;
  RunStatus status;
  CostBreakdown cost;
};

ScalarRun RunScalar(const Scenario& s, const CostOptions& cost) {
  ScalarRun out;
  const Simulator sim(s);
  out.status = sim.Run(ScalarRecorder{&out.rows});
  out.cost = EvaluateCost(s, cost);
  return out;
}

struct BatchRun {
  std::vector<std::vector<Row>> rows;  // per lane
  std::array<RunStatus, K> status;
  std::vector<CostBreakdown> cost;
};

// The cost's accumulator and every lane's rows, asking for τ_w and f.
struct BatchRecorder {
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;
  BatchCostAccumulator<K>* acc;
  BatchRun* out;
  int used;
  void operator()(const BatchSample<K>& smp) const {
    (*acc)(smp);
    for (int l = 0; l < used; ++l)
      if (smp.active[l]) out->rows[l].push_back(FromLane(smp, l));
  }
};

BatchRun RunBatch(const std::vector<Scenario>& scenarios, const CostOptions& options) {
  std::vector<const Scenario*> ptrs;
  for (const Scenario& s : scenarios) ptrs.push_back(&s);
  const BatchSimulator<K> sim(ptrs);
  const int used = sim.lanes_used();
  BatchRun out;
  out.rows.resize(used);
  std::array<Eigen::Vector3d, K> scale;
  for (int l = 0; l < K; ++l) scale[l] = EffortScale(scenarios[std::min(l, used - 1)]);
  const SimOptions& so = scenarios[0].sim;
  BatchCostAccumulator<K> acc(options, so.Ts, so.steps(), scale);
  out.status = sim.Run(BatchRecorder{&acc, &out, used});
  for (int l = 0; l < used; ++l) {
    CostBreakdown b;
    EXPECT_TRUE(PrecheckCost(scenarios[l], options, &b));
    FinishCost(scenarios[l], options, out.status[l], acc.error(l), acc.effort(l), acc.rate(l), &b);
    out.cost.push_back(b);
  }
  return out;
}

void ExpectLaneMatches(const ScalarRun& want, const std::vector<Row>& got,
                       const RunStatus& got_status, const CostBreakdown& got_cost,
                       const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(got_status.stable, want.status.stable);
  EXPECT_EQ(got_status.failure, want.status.failure);
  EXPECT_EQ(got_status.t_fail, want.status.t_fail);
  EXPECT_EQ(got_status.samples, want.status.samples);
  ASSERT_EQ(got.size(), want.rows.size());
  // Scale per quantity: its largest magnitude over the scalar run.
  Row scale{};
  for (const Row& r : want.rows)
    for (int q = 0; q < kQuantities; ++q) scale[q] = std::max(scale[q], std::abs(r[q]));
  double worst = 0.0;
  int worst_q = -1;
  long worst_k = -1;
  for (std::size_t k = 0; k < got.size(); ++k)
    for (int q = 0; q < kQuantities; ++q) {
      const double d = std::abs(got[k][q] - want.rows[k][q]) / std::max(scale[q], 1e-300);
      if (!(d <= worst)) {
        worst = d;
        worst_q = q;
        worst_k = static_cast<long>(k);
      }
    }
  EXPECT_LE(worst, 1e-12) << "quantity " << worst_q << " at k = " << worst_k;
  EXPECT_EQ(got_cost.status, want.cost.status);
  EXPECT_NEAR(got_cost.total, want.cost.total, 1e-12 * std::abs(want.cost.total));
  EXPECT_NEAR(got_cost.error, want.cost.error, 1e-12 * std::abs(want.cost.error));
  EXPECT_NEAR(got_cost.effort, want.cost.effort, 1e-12 * std::abs(want.cost.effort));
  EXPECT_NEAR(got_cost.rate, want.cost.rate, 1e-12 * std::abs(want.cost.rate));
  EXPECT_EQ(got_cost.t_fail, want.cost.t_fail);
}

// kWind: wind and waves on every lane (τ_w's products on the lanes), noise on
// the even lanes only, a line reference on the odd ones (two references per
// batch). kMixed: waves and noise on the even lanes, wind on the odd ones, so
// the lanes' disturbances differ in structure and each lane is evaluated by
// its own DisturbanceSum.
enum class Setting { kPaper, kLimits, kWavesNoise, kWind, kMixed };

const char* SettingName(Setting s) {
  switch (s) {
    case Setting::kPaper:
      return "paper";
    case Setting::kLimits:
      return "limits";
    case Setting::kWavesNoise:
      return "waves_noise";
    case Setting::kWind:
      return "wind";
    case Setting::kMixed:
      return "mixed";
  }
  return "?";
}

// Lane l of a batch: the paper scenario with lane-specific gains, hull,
// initial state and (waves, noise) seeds.
Scenario LaneScenario(testing::VariantForm vf, Setting setting, int l) {
  Scenario s = PaperScenario(vf.kind);
  s.controller.adrc.form = vf.form;
  s.sim.T = 20.0;
  s.controller.adrc.omega0 = {10.0 + 2.0 * l, 11.0 + l, 9.0 + 0.5 * l};
  s.controller.adrc.omegac = {2.0 + 0.1 * l, 1.8, 2.2 - 0.1 * l};
  s.plant.m11 *= 1.0 + 0.05 * l;
  s.plant.Xu *= 1.0 - 0.04 * l;
  s.sim.initial_state[1] = 10.0 - l;  // the paper's sway offset, per lane
  s.sim.initial_state[2] = 0.05 * l;
  if (setting == Setting::kLimits) {
    // Tight enough that both limits bind in the first seconds.
    s.controller.tau_max = Eigen::Vector3d(20.0, 20.0 + l, 5.0);
    s.controller.tau_rate_max = Eigen::Vector3d(40.0, 40.0, 10.0 - l);
  }
  if (setting == Setting::kWavesNoise) {
    WaveOptions w;
    w.hs_m = 0.1;
    w.seed = 3 + l;
    w.direction_rad = 0.3 * l;
    s.disturbances.push_back(w);
    s.noise.std = Eigen::Vector3d(0.01, 0.01 * (1 + l), 0.001);
    s.noise.seed = 7 + l;
  }
  WindOptions wind;
  wind.speed_m_s = 5.0 + l;
  wind.direction_rad = 0.4 * l;
  WaveOptions waves;
  waves.hs_m = 0.1;
  waves.seed = 3 + l;
  waves.direction_rad = 0.3 * l;
  const bool even = l % 2 == 0;
  if (setting == Setting::kWind) {
    s.disturbances.push_back(wind);
    s.disturbances.push_back(waves);
    if (!even) {
      s.reference.type = ReferenceOptions::Type::kLine;
      s.reference.y0 = 10.0;
      s.reference.psi0 = Reference::kPaperHeading;
    }
  }
  if (setting == Setting::kWind || setting == Setting::kMixed) {
    if (even) {
      s.noise.std = Eigen::Vector3d(0.01, 0.01, 0.001);
      s.noise.seed = 7 + l;
    }
  }
  if (setting == Setting::kMixed) s.disturbances.push_back(even ? DisturbanceTerm(waves) : wind);
  return s;
}

struct Case {
  testing::VariantForm vf;
  Setting setting;
};

class BatchVsScalar : public ::testing::TestWithParam<Case> {};

TEST_P(BatchVsScalar, EveryLaneMatchesItsScalarRun) {
  const Case c = GetParam();
  const CostOptions cost;
  // K lanes full, and K − 1 scenarios (or 1 when K = 1… 2) to exercise spare lanes.
  for (int count : {K, std::max(1, K - 1)}) {
    std::vector<Scenario> scenarios;
    for (int l = 0; l < count; ++l) scenarios.push_back(LaneScenario(c.vf, c.setting, l));
    const BatchRun got = RunBatch(scenarios, cost);
    ASSERT_EQ(static_cast<int>(got.rows.size()), count);
    for (int l = 0; l < count; ++l) {
      const ScalarRun want = RunScalar(scenarios[l], cost);
      EXPECT_TRUE(want.status.stable) << "the comparison wants stable runs";
      ExpectLaneMatches(want, got.rows[l], got.status[l], got.cost[l],
                        "lanes " + std::to_string(count) + ", lane " + std::to_string(l));
    }
  }
}

std::vector<Case> AllCases() {
  std::vector<Case> out;
  for (const testing::VariantForm& vf : testing::AllVariantForms())
    for (Setting s :
         {Setting::kPaper, Setting::kLimits, Setting::kWavesNoise, Setting::kWind, Setting::kMixed})
      out.push_back({vf, s});
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllVariants, BatchVsScalar, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return testing::VariantFormName(info.param.vf) + "_" +
                                  SettingName(info.param.setting);
                         });

// One lane leaves the error bound mid-run: it stops at the scalar run's
// failure time, with its sums up to there, and the other lanes are the
// same as when they run without it.
TEST(BatchSimulator, UnstableLaneIsMaskedAndOthersGoOn) {
  const testing::VariantForm vf{ObserverKind::kNheso, ObserverForm::kCurrent};
  std::vector<Scenario> scenarios;
  for (int l = 0; l < K; ++l) scenarios.push_back(LaneScenario(vf, Setting::kWavesNoise, l));
  // Lane 0 starts at rest and must reach the reference's 0.5 m/s surge: a
  // 0.3 m/s velocity bound stops it in the transient, after t = 0; the
  // others are the stable lanes of the test above.
  scenarios[0].sim.velocity_bound = 0.3;
  const CostOptions cost;
  const BatchRun got = RunBatch(scenarios, cost);
  const ScalarRun want0 = RunScalar(scenarios[0], cost);
  ASSERT_FALSE(want0.status.stable);
  EXPECT_GT(want0.status.t_fail, 0.0);
  EXPECT_LT(want0.status.t_fail, scenarios[0].sim.T);
  EXPECT_EQ(want0.status.failure, RunFailure::kVelocityBound);
  ExpectLaneMatches(want0, got.rows[0], got.status[0], got.cost[0], "failing lane");
  EXPECT_EQ(got.cost[0].status, CostStatus::kUnstableRun);
  for (int l = 1; l < K; ++l) {
    const ScalarRun want = RunScalar(scenarios[l], cost);
    ASSERT_TRUE(want.status.stable);
    ExpectLaneMatches(want, got.rows[l], got.status[l], got.cost[l], "lane " + std::to_string(l));
  }
}

// τ_w and f are the sink's to ask for: a sink without the traits (the
// robust cost's, the Monte Carlo's) gets zeros, although the lanes' waves
// and noise make both nonzero for a sink that asks (the test above).
TEST(BatchSimulator, DisturbanceOnlyForSinksThatAsk) {
  const testing::VariantForm vf{ObserverKind::kNheso, ObserverForm::kCurrent};
  std::vector<Scenario> scenarios;
  for (int l = 0; l < K; ++l) scenarios.push_back(LaneScenario(vf, Setting::kWavesNoise, l));
  std::vector<const Scenario*> ptrs;
  for (const Scenario& s : scenarios) ptrs.push_back(&s);
  const BatchSimulator<K> sim(ptrs);
  double plain = 0.0;
  sim.Run([&](const BatchSample<K>& smp) {
    for (int i = 0; i < 3; ++i)
      for (int l = 0; l < K; ++l)
        plain = std::max({plain, std::abs(smp.tau_w[i][l]), std::abs(smp.f[i][l])});
  });
  EXPECT_EQ(plain, 0.0);
  const BatchRun asked = RunBatch(scenarios, CostOptions{});
  double largest = 0.0;
  for (const Row& r : asked.rows[0])
    for (int q = 21; q < kQuantities; ++q) largest = std::max(largest, std::abs(r[q]));
  EXPECT_GT(largest, 0.0);
}

TEST(BatchSimulator, RefusesLanesOfAnotherStructure) {
  const testing::VariantForm vf{ObserverKind::kHeso, ObserverForm::kCurrent};
  const Scenario a = LaneScenario(vf, Setting::kPaper, 0);
  Scenario b = a;
  b.controller.adrc.observer = ObserverKind::kLeso;
  EXPECT_NE(BatchSimulator<K>::Incompatible(a, b).find("observer structure"), std::string::npos);
  Scenario c = a;
  c.sim.T = 10.0;
  EXPECT_NE(BatchSimulator<K>::Incompatible(a, c).find("sim.T"), std::string::npos);
  Scenario d = a;
  d.controller.tau_max = Eigen::Vector3d(20.0, 20.0, 5.0);
  EXPECT_NE(BatchSimulator<K>::Incompatible(a, d).find("saturation"), std::string::npos);
  Scenario e = a;
  e.controller.adrc.omega0 = {20.0, 20.0, 20.0};  // gains may differ
  EXPECT_EQ(BatchSimulator<K>::Incompatible(a, e), "");
  const std::vector<const Scenario*> mixed = {&a, &b};
  if (K >= 2) {
    EXPECT_THROW(BatchSimulator<K>{mixed}, std::invalid_argument);
  }
}

// The observers are designed once per thread for each distinct set of
// design inputs (batch_simulator.cc keeps the last designs): batches built
// one after another on this thread, each differing from the first in one
// input of a design only (form, b0, ω0 of one channel, ω_d, Ts, the
// observer's order), must each run on their own design, i.e. match their
// scalar runs to the 1e-12 of the tests above. Every change is far larger
// than that (a design from the wrong inputs moves L by percents).
TEST(BatchSimulator, EachDesignInputGetsItsOwnDesign) {
  const CostOptions cost;
  for (ObserverKind kind : {ObserverKind::kHeso, ObserverKind::kGeso}) {
    Scenario base = LaneScenario({kind, ObserverForm::kCurrent}, Setting::kPaper, 0);
    base.sim.T = 2.0;
    std::vector<Scenario> variants(7, base);
    variants[1].controller.adrc.form = ObserverForm::kPredictive;
    variants[2].controller.adrc.b0 *= 1.25;
    variants[3].controller.adrc.omega0[1] *= 1.1;
    variants[4].controller.adrc.omegad[2] = {0.5};
    variants[5].sim.Ts *= 0.5;
    variants[6].controller.adrc.geso_order = 2;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const std::vector<Scenario> one = {variants[v]};
      const BatchRun got = RunBatch(one, cost);
      const ScalarRun want = RunScalar(variants[v], cost);
      ExpectLaneMatches(
          want, got.rows[0], got.status[0], got.cost[0],
          "kind " + std::to_string(static_cast<int>(kind)) + ", variant " + std::to_string(v));
    }
  }
}

// The robust cost with its scenarios in lanes against the scalar path:
// 11 scenarios (no K of 2 or 4 divides it, so the last group has spare
// lanes), among them one the pre-check rejects (its lane stays empty), one
// that fails mid-run, and one of another observer, whose group then runs
// one by one. Same tolerance argument as above: the same operations, so
// 1e-12 relative bounds any contraction difference.
TEST(BatchSimulator, RobustCostBatchedEqualsScalar) {
  std::vector<Scenario> set;
  const testing::VariantForm vf{ObserverKind::kHeso, ObserverForm::kCurrent};
  for (int i = 0; i < 11; ++i) {
    Scenario s = LaneScenario(vf, Setting::kWavesNoise, i % 5);
    s.plant.m22 *= 0.8 + 0.05 * i;
    s.noise.seed = 100 + i;
    set.push_back(s);
  }
  // ωc Ts = 3: the discrete law alone is unstable, ρ ≥ 1, rejected unsimulated.
  set[3].controller.adrc.omegac = {300.0, 300.0, 300.0};
  set[5].sim.velocity_bound = 0.3;  // fails mid-run (as above)
  set[8].controller.adrc.observer = ObserverKind::kLeso;
  CostOptions cost;
  cost.criterion = ErrorCriterion::kItae;
  RobustCostOptions batched;
  batched.aggregate = Aggregate::kCvar;
  batched.threads = 2;
  RobustCostOptions scalar = batched;
  scalar.batched = false;
  const RobustCost got = EvaluateRobustCost(set, cost, batched);
  const RobustCost want = EvaluateRobustCost(set, cost, scalar);
  ASSERT_EQ(got.scenarios.size(), want.scenarios.size());
  EXPECT_EQ(want.scenarios[3].status, CostStatus::kLinearUnstable);
  EXPECT_EQ(want.scenarios[5].status, CostStatus::kUnstableRun);
  EXPECT_EQ(want.scenarios[0].status, CostStatus::kStable);
  for (std::size_t i = 0; i < want.scenarios.size(); ++i) {
    SCOPED_TRACE("scenario " + std::to_string(i));
    const CostBreakdown& g = got.scenarios[i];
    const CostBreakdown& w = want.scenarios[i];
    EXPECT_EQ(g.status, w.status);
    EXPECT_EQ(g.simulated, w.simulated);
    EXPECT_EQ(g.message, w.message);
    EXPECT_NEAR(g.total, w.total, 1e-12 * std::abs(w.total));
    EXPECT_NEAR(g.error, w.error, 1e-12 * std::abs(w.error));
    EXPECT_NEAR(g.effort, w.effort, 1e-12 * std::abs(w.effort));
    EXPECT_NEAR(g.rate, w.rate, 1e-12 * std::abs(w.rate));
    EXPECT_EQ(g.t_fail, w.t_fail);
    EXPECT_EQ(g.spectral_radius, w.spectral_radius);
  }
  EXPECT_NEAR(got.value, want.value, 1e-12 * std::abs(want.value));
}

}  // namespace
}  // namespace usvtune
