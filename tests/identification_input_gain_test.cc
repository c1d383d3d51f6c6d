// The input gain of the hull fit (optimizers/identification/input_gain.h,
// equations.md §13.8): a lever arm b and a thrust-curve gain k identified
// from thruster-level logs. The logs come from testing/foreign_log_maker.h
// (an integration independent of core/sim) with a known hull; its τ is
// split into the shaft speeds of twin thrusters at the true b and k, and
// mapped back with wrong initial values b₀, k₀, so that only the fitted
// gain can undo the difference. Asserted: the analytic Jacobian of the
// gain block matches central differences and the whole cost matches
// autodiff; with m11 fixed, b and k are recovered (clean: to the RK4
// discretization error; noisy: within 3 reported std); b alone is
// determined through the Munk coupling and reported with its std; a thrust
// gain with no coefficient to fix the scale is rejected naming the field.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "io/config_reader.h"
#include "io/identification/ident_config_reader.h"
#include "optimizers/identification/actuator_mapping.h"
#include "optimizers/identification/input_gain.h"
#include "optimizers/identification/shooting_residual.h"
#include "optimizers/identification/solver/hull_identifier.h"
#include "optimizers/identification/solver/shooting_cost.h"
#include "testing/foreign_log_maker.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::ForeignTruth;
using testing::kForeignNoise;
using testing::MakeForeignLog;
using testing::RelNear;
constexpr int P = HullParams::kSize;

constexpr double kLever = 0.5;                  // the true b [m]
constexpr double kK1 = 2e-5;                    // the true k1 [N / rpm²]
constexpr double kLever0 = 0.4, kK10 = 1.6e-5;  // the initial values, 20 % low

// The twin layout with b₀, k₀ and the requested parameters identified.
ActuatorMapping Mapping(bool lever, bool thrust, double lever0 = kLever0) {
  ActuatorMapping m = ActuatorMapping::Twin("n_l", "n_r", lever0);
  m.thrust_curve = ThrustCurve{kK10, 0.0};
  m.identify_lever_arm = lever;
  m.identify_thrust_gain = thrust;
  return m;
}

// The log's τ as shaft speeds of thrusters at the true b and k
// (F_l,r = τ_x/2 ± τ_n/b, n = sign(F) √(|F|/k)), mapped back with b₀, k₀.
IdentificationLog ThrusterLog(const IdentificationLog& truth, const ActuatorMapping& m) {
  IdentificationLog log = truth;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const Eigen::Vector3d& tau = truth.tau_b[k];
    const double fl = tau[0] / 2 + tau[2] / kLever, fr = tau[0] / 2 - tau[2] / kLever;
    const std::array<double, 2> n = {std::copysign(std::sqrt(std::abs(fl) / kK1), fl),
                                     std::copysign(std::sqrt(std::abs(fr) / kK1), fr)};
    log.tau_b[k] = m.Tau(n);
  }
  return log;
}

HullIdentifierOptions Options(const ActuatorMapping& m) {
  HullIdentifierOptions o;
  o.threads = 1;
  o.max_iterations = 300;  // as identification_foreign_log_test: where it lands, not how fast
  o.input_gain = m.InputGain();
  return o;
}

const GainEstimate& Estimate(const HullIdentificationResult& r, const std::string& name) {
  for (const GainEstimate& g : r.gain_estimates)
    if (g.name == name) return g;
  ADD_FAILURE() << "no estimate " << name;
  static const GainEstimate none;
  return none;
}

TEST(InputGain, MappingSpansThePhysicalParameters) {
  // log g = φ_k (1, 1, 1) + φ_b e_n: k alone scales every input (the
  // common-factor direction), b alone only the yaw input.
  EXPECT_FALSE(Mapping(false, false).InputGain().identified());
  EXPECT_TRUE(Mapping(false, true).InputGain().ScalesEveryInput());
  EXPECT_FALSE(Mapping(true, false).InputGain().ScalesEveryInput());
  EXPECT_TRUE(Mapping(true, true).InputGain().ScalesEveryInput());
  // b = b₀ g_n / g_x and k = k₀ g_x at g = (1.2, 1.2, 1.5): k = 1.2 k₀,
  // b = 1.25 b₀; a log-covariance of 0.01 on log g_x alone gives std(k) =
  // 0.1 k and std(b) = 0.1 b (var(log b) = var(log g_x)).
  const InputGainOptions g = Mapping(true, true).InputGain();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = 0.01;
  const std::vector<GainEstimate> e = EstimateGainParameters(
      g, Eigen::Vector3d(std::log(1.2), std::log(1.2), std::log(1.5)), cov, true);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].name, "thrust_curve.k1");
  EXPECT_TRUE(RelNear(e[0].value, 1.2 * kK10, 1e-14));
  EXPECT_TRUE(RelNear(e[0].std_dev, 0.1 * e[0].value, 1e-14));
  EXPECT_EQ(e[1].name, "lever_arm");
  EXPECT_TRUE(RelNear(e[1].value, 1.25 * kLever0, 1e-14));
  EXPECT_TRUE(RelNear(e[1].std_dev, 0.1 * e[1].value, 1e-14));
  EXPECT_TRUE(RelNear(e[1].lower95, e[1].value * std::exp(-1.959963984540054 * 0.1), 1e-14));
}

// A segment of the noisy thruster log with every block free, at a θ, b,
// g and states off the truth.
struct SegmentFixture {
  IdentificationLog log =
      ThrusterLog(MakeForeignLog(ForeignTruth(), 10.0, 30.0, 1.0, 3), Mapping(true, true));
  ShootingWeights w;
  ShootingSegment seg;
  std::array<double, P> q;
  std::array<double, 3> b = {0.05, -0.02, 0.01};
  std::array<double, 3> lg = {0.1, -0.05, 0.2};
  std::array<double, 6> s0, s1;
  SegmentFixture() {
    for (int c = 0; c < kIdentChannels; ++c) {
      w.inv_sigma[c] = 1.0 / kForeignNoise[c];
      w.inv_continuity[c] = 10.0 / kForeignNoise[c];
    }
    seg.log = &log;
    seg.i0 = 100;
    seg.i1 = 150;
    seg.has_next = true;
    seg.used.fill(true);
    seg.max_speed = Eigen::Vector3d(1.0, 0.3, 0.2);
    seg.max_dt = 0.1;
    seg.weights = &w;
    for (int i = 0; i < P; ++i) q[i] = BlockValue(i, 1.1 * ForeignTruth()[i] + (i >= 6 ? 0.5 : 0));
    for (int i = 0; i < 6; ++i) {
      s0[i] = log.z[seg.i0][i] + 0.01;
      s1[i] = log.z[seg.i1][i] - 0.01;
    }
  }
  std::vector<double*> blocks() { return {q.data(), b.data(), lg.data(), s0.data(), s1.data()}; }
};

TEST(InputGain, SensitivityMatchesCentralDifferences) {
  SegmentFixture f;
  const ShootingCost<true, true, true> cost(f.seg);
  const int nr = cost.num_residuals();
  std::vector<double*> blocks = f.blocks();
  std::vector<double> r0(nr), jg(nr * 3);
  std::vector<double*> jac(5, nullptr);
  jac[2] = jg.data();
  ASSERT_TRUE(cost.Evaluate(blocks.data(), r0.data(), jac.data()));
  // Central differences in log g with step h: truncation h²/6 |r'''|, and
  // r depends on log g through g = e^{log g} times a smooth run, so |r'''|
  // is of the order of the column's scale: ≤ 1e-12 of it at h = 1e-6.
  // Rounding: each residual carries ~1e-13 relative error (50 RK4 steps of
  // 1e-16), divided by 2h: ε_r max|r| / h. The tolerance adds both, ×10.
  constexpr double h = 1e-6;
  double rmax = 0.0;
  for (double e : r0) rmax = std::max(rmax, std::abs(e));
  for (int j = 0; j < 3; ++j) {
    std::vector<double> rp(nr), rm(nr);
    const double keep = f.lg[j];
    f.lg[j] = keep + h;
    ASSERT_TRUE(cost.Evaluate(blocks.data(), rp.data(), nullptr));
    f.lg[j] = keep - h;
    ASSERT_TRUE(cost.Evaluate(blocks.data(), rm.data(), nullptr));
    f.lg[j] = keep;
    double scale = 0.0;
    for (int i = 0; i < nr; ++i) scale = std::max(scale, std::abs(jg[i * 3 + j]));
    // τ_y = 0 (twin thrusters): g_y moves nothing, and both sides are 0.
    if (j != 1) {
      ASSERT_GT(scale, 0.0) << "g_" << j << " moves no residual";
    }
    const double tol = 10 * (1e-12 * scale + 1e-13 * rmax / h);
    for (int i = 0; i < nr; ++i)
      ASSERT_NEAR(jg[i * 3 + j], (rp[i] - rm[i]) / (2 * h), tol) << "g_" << j << " residual " << i;
  }
}

TEST(InputGain, CostMatchesAutodiffOfTheFunctor) {
  // As tests/identification_sensitivity_test.cc, with the gain block: the
  // same RK4 map differentiated two ways, equal to rounding (1e-8 of each
  // column's largest entry; the residual-only path is the functor's own).
  SegmentFixture f;
  using F = ShootingResidual<true, true, true>;
  const int nr = f.seg.num_residuals();
  ceres::AutoDiffCostFunction<F, ceres::DYNAMIC, P, 3, 3, 6, 6> autodiff(new F(f.seg), nr);
  const ShootingCost<true, true, true> analytic(f.seg);
  ASSERT_EQ(analytic.parameter_block_sizes(), autodiff.parameter_block_sizes());
  std::vector<double*> blocks = f.blocks();
  const std::vector<int32_t>& sizes = autodiff.parameter_block_sizes();
  std::vector<std::vector<double>> ja(5), jb(5);
  std::vector<double*> pa(5), pb(5);
  for (int k = 0; k < 5; ++k) {
    ja[k].assign(nr * sizes[k], 0.0);
    jb[k].assign(nr * sizes[k], 7.0);
    pa[k] = ja[k].data();
    pb[k] = jb[k].data();
  }
  std::vector<double> ra(nr), rb(nr);
  ASSERT_TRUE(autodiff.Evaluate(blocks.data(), ra.data(), pa.data()));
  ASSERT_TRUE(analytic.Evaluate(blocks.data(), rb.data(), pb.data()));
  for (int i = 0; i < nr; ++i)
    EXPECT_TRUE(RelNear(rb[i], ra[i], 1e-12, std::max(1.0, std::abs(ra[i])))) << i;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < sizes[k]; ++j) {
      double scale = 0.0;
      for (int i = 0; i < nr; ++i) scale = std::max(scale, std::abs(ja[k][i * sizes[k] + j]));
      for (int i = 0; i < nr; ++i)
        ASSERT_TRUE(RelNear(jb[k][i * sizes[k] + j], ja[k][i * sizes[k] + j], 1e-8,
                            std::max(scale, 1e-300)))
            << "block " << k << " column " << j << " residual " << i;
    }
}

TEST(InputGain, CleanLogRecoversLeverArmAndThrustGainWithFixedMass) {
  // The log's integrator (h = 1 ms) and the fit's (one RK4 step per 0.1 s)
  // differ by < 1e-5 relative (identification_foreign_log_test); the gains
  // absorb about that, amplified by the conditioning of b, which the data
  // see only through the Munk coupling (m11 fixed: k from surge, b from
  // yaw against m22 − m11): 1e-3 relative leaves a margin of 100 on k.
  const ActuatorMapping m = Mapping(true, true);
  const IdentificationLog log = ThrusterLog(MakeForeignLog(ForeignTruth(), 10.0, 300.0, 0.0, 1), m);
  HullIdentifierOptions o = Options(m);
  o.fixed[0] = ForeignTruth().m11;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << r.failure_message;
  EXPECT_TRUE(r.exact_fit);
  EXPECT_NEAR(Estimate(r, "thrust_curve.k1").value / kK1, 1.0, 1e-3);
  EXPECT_NEAR(Estimate(r, "lever_arm").value / kLever, 1.0, 1e-3);
  for (int i = 1; i < 6; ++i)
    EXPECT_NEAR(r.theta[i] / ForeignTruth()[i], 1.0, 1e-3) << HullParams::kNames[i];
}

// Within 3 reported std: a 0.27 % chance each for calibrated std.
void ExpectWithinThreeStd(const HullIdentificationResult& r, const std::string& what) {
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << what << ": " << r.failure_message;
  ASSERT_TRUE(r.summary.covariance_ok) << what;
  for (int i = 0; i < P; ++i)
    if (!r.fixed[i] && !r.at_bound[i]) {
      EXPECT_LE(std::abs(r.theta[i] - ForeignTruth()[i]), 3 * r.std_dev[i])
          << what << ": " << HullParams::kNames[i] << " = " << r.theta[i] << " ± " << r.std_dev[i];
    }
  for (const GainEstimate& g : r.gain_estimates) {
    const double truth = g.name == "lever_arm" ? kLever : kK1;
    EXPECT_GT(g.std_dev, 0) << what << ": " << g.name;
    EXPECT_LE(std::abs(g.value - truth), 3 * g.std_dev)
        << what << ": " << g.name << " = " << g.value << " ± " << g.std_dev;
    EXPECT_LE(g.lower95, g.value);
    EXPECT_GE(g.upper95, g.value);
  }
}

TEST(InputGain, NoisyLogRecoversLeverArmAndThrustGainWithinThreeStd) {
  // m11 fixed: k from surge, b from the Munk moment. m33 fixed: b k from
  // yaw, k through the Munk moment. The quadratic terms are free (their
  // optimum is their bound 0).
  for (const int fixed : {0, 2}) {
    const ActuatorMapping m = Mapping(true, true);
    const IdentificationLog log =
        ThrusterLog(MakeForeignLog(ForeignTruth(), 10.0, 300.0, 1.0, 7), m);
    HullIdentifierOptions o = Options(m);
    o.fixed[fixed] = ForeignTruth()[fixed];
    const HullIdentificationResult r = IdentifyHull({log}, o);
    ExpectWithinThreeStd(r, std::string("fixed ") + std::string(HullParams::kNames[fixed]));
    EXPECT_FALSE(r.exact_fit);
  }
}

// b rests on the Munk moment in a shallow valley (11 % std) while the
// quadratic terms sit on their bound 0: before the bounds were an active set
// (equations.md §13.3) the fit stopped wherever the start put b (0.344 from
// 0.4, 0.543 from 0.6; benchmarks/RESULTS.md, h3-identgain). From either
// side of the truth it must now reach one optimum: along b the cost is
// ½ (Δb/σ_b)² above its minimum, so Ceres' function tolerance (1e-10 of a
// cost ≈ 7e3) leaves Δb ≈ 1e-3 σ_b; 0.05 σ_b is 40 times that.
TEST(InputGain, LeverArmDoesNotDependOnTheStart) {
  std::vector<double> b, std_b;
  for (const double lever0 : {0.4, 0.6}) {
    const ActuatorMapping m = Mapping(true, true, lever0);
    const IdentificationLog log =
        ThrusterLog(MakeForeignLog(ForeignTruth(), 10.0, 300.0, 1.0, 7), m);
    HullIdentifierOptions o = Options(m);
    o.fixed[0] = ForeignTruth().m11;
    const HullIdentificationResult r = IdentifyHull({log}, o);
    ASSERT_EQ(r.failure, HullFitFailure::kNone) << lever0 << ": " << r.failure_message;
    b.push_back(Estimate(r, "lever_arm").value);
    std_b.push_back(Estimate(r, "lever_arm").std_dev);
  }
  EXPECT_LE(std::abs(b[0] - b[1]), 0.05 * std_b[0]) << b[0] << " vs " << b[1] << " ± " << std_b[0];
  EXPECT_LE(std::abs(b[0] - kLever), 3 * std_b[0]);
}

TEST(InputGain, LeverArmAloneIsDeterminedThroughTheCoupling) {
  // b scales only the yaw input; surge fixes the scale of m11 and m22, and
  // the Munk moment (m22 − m11) u v then fixes the yaw equation's: no
  // coefficient needs fixing, and b comes with its (larger) std.
  // k is given here, at its true value.
  ActuatorMapping m = Mapping(true, false);
  m.thrust_curve = ThrustCurve{kK1, 0.0};
  const IdentificationLog log = ThrusterLog(MakeForeignLog(ForeignTruth(), 10.0, 300.0, 1.0, 7), m);
  const HullIdentifierOptions o = Options(m);
  std::string why;
  ASSERT_TRUE(o.IsValid(&why)) << why;
  ExpectWithinThreeStd(IdentifyHull({log}, o), "lever arm alone");
}

TEST(InputGain, ThrustGainWithNothingToFixTheScaleIsRejected) {
  HullIdentifierOptions o = Options(Mapping(false, true));
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("input_gain: ", 0), 0u) << why;
  EXPECT_NE(why.find("fixed.m11"), std::string::npos) << why;
  o.fixed[2] = 6.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.fixed[2] = std::nullopt;
  o.fixed[6] = 0.0;  // a coefficient held at 0 does not fix a scale
  EXPECT_FALSE(o.IsValid(&why));
  // The config names the key and what to fix.
  const char* config = R"({"actuators": {"layout": "twin", "columns": ["n_l", "n_r"],
      "lever_arm": 0.5, "thrust_curve": {"k1": {"identify": true, "initial": 2e-5}}}})";
  try {
    LoadIdentConfigText(config, "i.json");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("i.json: actuators.thrust_curve.k1.identify: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("fix m11 or m33"), std::string::npos) << msg;
  }
  const IdentConfig ok = LoadIdentConfigText(
      R"({"fixed": {"m11": 25.8}, "actuators": {"layout": "twin", "columns": ["n_l", "n_r"],
          "lever_arm": {"identify": true, "initial": 0.4},
          "thrust_curve": {"k1": {"identify": true, "initial": 2e-5}}}})",
      "i.json");
  EXPECT_EQ(ok.identifier.input_gain.directions.cols(), 2);
  EXPECT_EQ(ok.resolved["actuators"]["lever_arm"]["identify"], true);
}

}  // namespace
}  // namespace usvtune
