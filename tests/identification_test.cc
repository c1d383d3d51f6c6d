// Hull identification (equations.md §13, optimizers/identification/solver/hull_identifier.h) on
// seeded logs made by the core simulator's open-loop mode (testing/identification_log_maker.h):
// exact recovery from noise-free data, accuracy and interval coverage with
// a realistic sensor noise, calibration over seeded draws, the segment Jacobian
// against central differences, fixed parameters, and the joint fit of two
// logs that each excite only some DOFs.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/model/random.h"
#include "optimizers/identification/shooting_residual.h"
#include "optimizers/identification/solver/hull_identifier.h"
#include "testing/identification_log_maker.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::ExperimentSpec;
using testing::IssueNoise;
using testing::MakeExperimentLog;
using testing::RelNear;

constexpr int P = HullParams::kSize;

double RelError(const HullParams& a, const HullParams& b, int i) {
  return std::abs(a[i] / b[i] - 1.0);
}

TEST(HullIdentification, NoiseFreeLogRecoversEveryParameterToRounding) {
  // The identifier integrates the simulator's model with the simulator's
  // RK4 step, so without noise the residual at the truth is rounding, and
  // Gauss–Newton converges quadratically on a zero-residual problem: what
  // is left is ε times the conditioning of the θ block. Measured: at most
  // 3e-12 (Yv); 1e-9 allows a condition number of ~1e7, and is 5e6 times
  // well inside 0.5 %.
  const HullParams truth = Cybership2Hull();
  const IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
  const HullIdentificationResult r = IdentifyHull({log}, HullIdentifierOptions{});
  EXPECT_EQ(r.summary.status, HullIdentificationSummary::Status::kConverged)
      << r.summary.BriefReport();
  EXPECT_EQ(r.failure, HullFitFailure::kNone) << r.failure_message;
  for (int i = 0; i < P; ++i)
    EXPECT_TRUE(RelNear(r.theta[i], truth[i], 1e-9))
        << HullParams::kNames[i] << ": " << r.theta[i] / truth[i] - 1;
  // Simulated versus logged: the free runs reproduce the log to rounding.
  for (int c = 0; c < kIdentChannels; ++c) {
    EXPECT_LT(r.nrmse_estimation[c], 1e-6) << kIdentChannelNames[c];
    EXPECT_LT(r.nrmse_validation[c], 1e-6) << kIdentChannelNames[c];
  }
}

TEST(HullIdentification, NoisyLogMassesAndLinearDampingWithinFivePercent) {
  // Realistic sensor noise on all six channels, 120 s at 10 Hz; σ is estimated.
  const HullParams truth = Cybership2Hull();
  ExperimentSpec spec;
  spec.T = 120.0;
  spec.noise = IssueNoise();
  spec.noise_seed = 11;
  const IdentificationLog log = MakeExperimentLog(spec);
  const HullIdentificationResult r = IdentifyHull({log}, HullIdentifierOptions{});
  ASSERT_TRUE(r.summary.covariance_ok) << r.summary.BriefReport();
  for (int i = 0; i < 6; ++i)
    EXPECT_TRUE(RelNear(r.theta[i], truth[i], 0.05)) << HullParams::kNames[i];
  for (int i = 6; i < P; ++i) {
    EXPECT_LE(r.lower95[i], truth[i]) << HullParams::kNames[i];
    EXPECT_GE(r.upper95[i], truth[i]) << HullParams::kNames[i];
  }
  // The residual-based noise std: with ~1000 samples per channel its own
  // relative std is about 1/√(2·1000) ≈ 2 %; 10 % leaves room for the fit.
  const std::array<double, kIdentChannels> sigma = IssueNoise();
  for (int c = 0; c < kIdentChannels; ++c) {
    EXPECT_TRUE(r.noise_estimated[c]);
    EXPECT_TRUE(RelNear(r.noise_std[c], sigma[c], 0.10)) << kIdentChannelNames[c];
  }
  // The hold-out is predicted by a free run: its error must stay a small
  // fraction of the signal.
  for (int c = 0; c < kIdentChannels; ++c) EXPECT_LT(r.nrmse_validation[c], 0.2);
}

TEST(HullIdentification, NinetyFivePercentIntervalsAreCalibrated) {
  // 12 seeded noise draws on a short log, 108 (parameter, draw) pairs.
  // Containing the truth is not enough (an infinite interval does), so the
  // width is checked against what the draws show, in log θ, where the
  // interval is ±1.96 std:
  //  - the spread of the 12 estimates in units of their own reported std
  //    (s = √(Σ ((log θ̂ − mean)/std)² / 11)) is 1 for calibrated intervals;
  //    pooled over the 9 parameters (99 degrees of freedom if they were
  //    independent, fewer as they are correlated) it is within [0.73, 1.26]
  //    at 99.9 %. Measured: 0.82, per parameter 0.42 (m11), 0.48 (m22),
  //    0.8 … 1.03 for the others: the intervals are conservative, mostly on
  //    the masses, since the continuity residuals are weighted as if they
  //    were measurements with σ/10 (equations.md §13) while their true defect is
  //    noise-free. The bounds allow that (pooled ≥ 0.6: at most 1.7 times
  //    too wide on average, per parameter ≥ 0.3) but not an interval that
  //    is too narrow (pooled ≤ 1.3, per parameter ≤ 2: 11 degrees of
  //    freedom put a calibrated one below 1.73 at 99.9 %).
  //  - coverage from below: ≤ 80 % would be 5 binomial standard deviations
  //    under 95 %; from above: all 108 inside has probability 0.95^108 =
  //    0.4 % for calibrated intervals. Measured: 107.
  // The larger version is benchmarks/identify_benchmark.cc.
  const HullParams truth = Cybership2Hull();
  constexpr int kDraws = 12;
  int inside = 0, total = 0;
  std::array<std::array<double, kDraws>, P> est{}, sd{};
  for (int d = 0; d < kDraws; ++d) {
    ExperimentSpec spec;
    spec.T = 40.0;
    spec.noise = IssueNoise();
    spec.noise_seed = 101 + d;
    const HullIdentificationResult r =
        IdentifyHull({MakeExperimentLog(spec)}, HullIdentifierOptions{});
    ASSERT_TRUE(r.summary.covariance_ok) << "draw " << d;
    for (int i = 0; i < P; ++i, ++total) {
      inside += r.lower95[i] <= truth[i] && truth[i] <= r.upper95[i];
      est[i][d] = std::log(r.theta[i]);
      sd[i][d] = r.std_dev[i] / r.theta[i];  // std of log θ (delta method, exact here)
      ASSERT_TRUE(std::isfinite(sd[i][d]) && sd[i][d] > 0) << HullParams::kNames[i];
    }
  }
  double pooled = 0.0;
  for (int i = 0; i < P; ++i) {
    double mean = 0.0, ss = 0.0;
    for (int d = 0; d < kDraws; ++d) mean += est[i][d] / kDraws;
    for (int d = 0; d < kDraws; ++d)
      ss += (est[i][d] - mean) * (est[i][d] - mean) / (sd[i][d] * sd[i][d]);
    const double spread = std::sqrt(ss / (kDraws - 1));
    RecordProperty(std::string("spread_over_std_") + std::string(HullParams::kNames[i]),
                   testing::Sci(spread));
    EXPECT_GE(spread, 0.3) << HullParams::kNames[i] << ": interval far wider than the spread";
    EXPECT_LE(spread, 2.0) << HullParams::kNames[i] << ": interval narrower than the spread";
    pooled += ss;
  }
  pooled = std::sqrt(pooled / (P * (kDraws - 1)));
  RecordProperty("spread_over_std", testing::Sci(pooled));
  RecordProperty("coverage", testing::Sci(double(inside) / total));
  EXPECT_GE(pooled, 0.6);
  EXPECT_LE(pooled, 1.3);
  EXPECT_GT(inside, 0.8 * total) << inside << " of " << total << " intervals hold the truth";
  EXPECT_LT(inside, total) << "every interval holds the truth: too wide";
}

TEST(HullIdentification, SegmentJacobianMatchesCentralDifferences) {
  ExperimentSpec spec;
  spec.noise = IssueNoise();
  const IdentificationLog log = MakeExperimentLog(spec);
  ShootingWeights w;
  const std::array<double, kIdentChannels> sigma = IssueNoise();
  for (int c = 0; c < kIdentChannels; ++c) {
    w.inv_sigma[c] = 1.0 / sigma[c];
    w.inv_continuity[c] = 10.0 / sigma[c];
  }
  ShootingSegment seg;
  seg.log = &log;
  seg.i0 = 100;
  seg.i1 = 150;
  seg.has_next = true;
  seg.used = {true, true, true, true, true, true};
  seg.weights = &w;
  using F = ShootingResidual<true, true>;
  const int nr = seg.num_residuals();
  ceres::AutoDiffCostFunction<F, ceres::DYNAMIC, 9, 3, 6, 6> cost(new F(seg), nr);

  // A point away from the truth, so that no derivative vanishes by symmetry.
  std::array<double, 9> th;
  for (int i = 0; i < P; ++i) th[i] = BlockValue(i, 1.1 * Cybership2Hull()[i]);
  std::array<double, 3> b = {0.1, -0.05, 0.02};
  std::array<double, 6> s0, s1;
  for (int i = 0; i < 6; ++i) {
    s0[i] = log.z[seg.i0][i] + 0.01;
    s1[i] = log.z[seg.i1][i] - 0.01;
  }
  std::array<double*, 4> blocks = {th.data(), b.data(), s0.data(), s1.data()};
  const std::array<int, 4> sizes = {9, 3, 6, 6};
  std::vector<double> res(nr);
  std::array<std::vector<double>, 4> jac;
  std::array<double*, 4> jp;
  for (int k = 0; k < 4; ++k) {
    jac[k].resize(nr * sizes[k]);
    jp[k] = jac[k].data();
  }
  ASSERT_TRUE(cost.Evaluate(blocks.data(), res.data(), jp.data()));
  std::vector<double> rp(nr), rm(nr);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < sizes[k]; ++j) {
      double& x = blocks[k][j];
      const double x0 = x, h = 1e-6 * std::max(1.0, std::abs(x0));
      x = x0 + h;
      ASSERT_TRUE(cost.Evaluate(blocks.data(), rp.data(), nullptr));
      x = x0 - h;
      ASSERT_TRUE(cost.Evaluate(blocks.data(), rm.data(), nullptr));
      x = x0;
      // Central difference: truncation O(h² f''') and rounding O(ε |r| / h),
      // both below 1e-6 of the column's largest entry here.
      double scale = 0.0;
      for (int i = 0; i < nr; ++i) scale = std::max(scale, std::abs(jac[k][i * sizes[k] + j]));
      for (int i = 0; i < nr; ++i) {
        const double fd = (rp[i] - rm[i]) / (2 * h);
        ASSERT_TRUE(RelNear(jac[k][i * sizes[k] + j], fd, 1e-6, std::max(scale, 1e-3)))
            << "block " << k << " parameter " << j << " residual " << i;
      }
    }
}

TEST(HullIdentification, FixedParameterStaysFixed) {
  // m33 held at a wrong value and Nr at its true one: both come back
  // exactly as given, with zero std, while the others are still fitted.
  const HullParams truth = Cybership2Hull();
  const IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
  HullIdentifierOptions o;
  o.fixed[2] = 3.0;
  o.fixed[5] = truth.Nr;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  EXPECT_EQ(r.theta[2], 3.0);
  EXPECT_EQ(r.theta[5], truth.Nr);
  EXPECT_TRUE(r.fixed[2] && r.fixed[5]);
  EXPECT_EQ(r.std_dev[2], 0.0);
  EXPECT_EQ(r.flag[2], "fixed");
  // The others moved from their start (they were fitted, to compensate).
  int moved = 0;
  for (int i = 0; i < P; ++i) moved += !r.fixed[i] && r.theta[i] != r.initial[i];
  EXPECT_EQ(moved, P - 2);
  // With the fixed values right, everything else is exact again.
  o.fixed[2] = truth.m33;
  const HullIdentificationResult ok = IdentifyHull({log}, o);
  for (int i = 0; i < P; ++i) EXPECT_TRUE(RelNear(ok.theta[i], truth[i], 0.005));
}

TEST(HullIdentification, JointFitOfTwoPartialLogsBeatsEitherAlone) {
  // Log A drives surge only (v = r = 0: sway and yaw parameters unseen);
  // log B drives sway and yaw only (u = 0: m11, Xu, Xuu unseen in X, and
  // m11 u r, (m22 − m11) u v vanish). Together they see everything.
  const HullParams truth = Cybership2Hull();
  ExperimentSpec a;
  a.offset = {0.5, 0.0, 0.0};
  a.amplitude = {1.0, 0.0, 0.0};
  a.noise = IssueNoise();
  a.noise_seed = 5;
  ExperimentSpec b = a;
  b.offset = {0.0, 0.0, 0.0};
  b.amplitude = {0.0, 2.0, 0.5};
  b.noise_seed = 6;
  b.excitation_seed = 2;
  const IdentificationLog la = MakeExperimentLog(a, "surge.csv");
  const IdentificationLog lb = MakeExperimentLog(b, "sway_yaw.csv");
  const auto error = [&](const HullIdentificationResult& r) {
    double e = 0.0;
    for (int i = 0; i < P; ++i) e += RelError(r.theta, truth, i);
    return e;
  };
  const HullIdentifierOptions o;
  const double ea = error(IdentifyHull({la}, o)), eb = error(IdentifyHull({lb}, o));
  const HullIdentificationResult joint = IdentifyHull({la, lb}, o);
  const double ej = error(joint);
  RecordProperty("error_a", testing::Sci(ea));
  RecordProperty("error_b", testing::Sci(eb));
  RecordProperty("error_joint", testing::Sci(ej));
  EXPECT_LT(ej, ea);
  EXPECT_LT(ej, eb);
  // And the joint fit is good in absolute terms: every parameter within 10 %.
  for (int i = 0; i < P; ++i)
    EXPECT_TRUE(RelNear(joint.theta[i], truth[i], 0.10)) << HullParams::kNames[i];
}

TEST(HullIdentification, PoorlyExcitedParametersAreFlagged) {
  // Surge barely driven (RMS 0.1 N, no offset: |u| ≲ 0.1 m/s), so Xuu |u| u
  // is a few hundredths of a newton against a realistic sensor noise. Measured
  // relative stds at this seed: Xuu 0.15, Xu 0.046, Yv 0.052, every other
  // coefficient below 0.01. With the threshold at 0.1 the warning must
  // flag Xuu and only Xuu: it discriminates, it does not fire on all.
  ExperimentSpec spec;
  spec.offset = {0.0, 0.0, 0.0};
  spec.amplitude = {0.1, 2.0, 0.5};
  spec.noise = IssueNoise();
  spec.noise_seed = 21;
  HullIdentifierOptions o;
  o.warn_relative_std = 0.1;
  const HullIdentificationResult r = IdentifyHull({MakeExperimentLog(spec)}, o);
  const int xuu = 6;
  ASSERT_EQ(std::string(HullParams::kNames[xuu]), "Xuu");
  for (int i = 0; i < P; ++i)
    EXPECT_EQ(r.flag[i] == "poorly excited", i == xuu)
        << HullParams::kNames[i] << ": relative std " << r.std_dev[i] / r.theta[i];
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.rfind("Xuu: relative std", 0) == 0;
  EXPECT_TRUE(warned);

  // Surge at 0.03 N. With log θ for every coefficient the noise at this
  // seed drove Xu and Nrr towards 0, where a log-θ column θ ∂r/∂θ
  // vanishes, and the Jacobian went rank-deficient. The damping is now
  // fitted as itself (≥ 0, equations.md §13.3), whose column does not
  // vanish at 0: the weak surge is a large std, not a missing covariance.
  // Every coefficient gets a std, and the truth lies within 3 of them
  // (each check fails with probability 0.27 % for a calibrated std).
  spec.amplitude = {0.03, 2.0, 0.5};
  const HullIdentificationResult weak = IdentifyHull({MakeExperimentLog(spec)}, o);
  ASSERT_EQ(weak.failure, HullFitFailure::kNone) << weak.failure_message;
  ASSERT_TRUE(weak.summary.covariance_ok);
  const HullParams truth = Cybership2Hull();
  for (int i = 0; i < P; ++i) {
    EXPECT_TRUE(std::isfinite(weak.std_dev[i]) && weak.std_dev[i] > 0) << HullParams::kNames[i];
    EXPECT_LE(std::abs(weak.theta[i] - truth[i]), 3 * weak.std_dev[i]) << HullParams::kNames[i];
  }
}

TEST(HullIdentification, UnexcitedDofsAreNamedAndTheFitIsUnusable) {
  // Surge only, noise-free (v = r = 0 throughout, exactly): the sway and
  // yaw equations are 0 = 0 whatever m22, m33, Yv, Nr, Yvv, Nrr are, so
  // their Jacobian columns vanish once the segment states are fitted. The
  // surge coefficients stay determined.
  ExperimentSpec spec;
  spec.amplitude = {1.0, 0.0, 0.0};
  const HullIdentificationResult r =
      IdentifyHull({MakeExperimentLog(spec)}, HullIdentifierOptions{});
  EXPECT_EQ(r.failure, HullFitFailure::kUndetermined) << r.summary.BriefReport();
  EXPECT_EQ(r.undetermined, (std::vector<std::string>{"m22", "m33", "Yv", "Nr", "Yvv", "Nrr"}))
      << r.failure_message;
  EXPECT_NE(r.failure_message.find("m22, m33, Yv, Nr, Yvv, Nrr"), std::string::npos)
      << r.failure_message;

  // An all-zero log (no force, no motion) determines nothing; the solver
  // "converges" at once, which must not pass for a result.
  IdentificationLog zero = MakeExperimentLog(ExperimentSpec{});
  for (Vec6d& z : zero.z) z.setZero();
  for (Eigen::Vector3d& tau : zero.tau_b) tau.setZero();
  const HullIdentificationResult z = IdentifyHull({zero}, HullIdentifierOptions{});
  EXPECT_EQ(z.failure, HullFitFailure::kUndetermined);
  EXPECT_EQ(z.undetermined.size(), std::size_t(P)) << z.failure_message;

  // A good log is usable and names nothing.
  const HullIdentificationResult good =
      IdentifyHull({MakeExperimentLog(ExperimentSpec{})}, HullIdentifierOptions{});
  EXPECT_EQ(good.failure, HullFitFailure::kNone) << good.failure_message;
  EXPECT_TRUE(good.undetermined.empty());
  EXPECT_TRUE(good.failure_message.empty());
}

TEST(HullIdentification, MinimumSamplesIsClosedFormAndMatchesCounting) {
  // The reference: count n up until one segment fits in the estimation part
  // (with a hold-out, of at least one sample), on small cases.
  const auto estimation_end = [](std::size_t n, double h) {
    const auto e = static_cast<std::size_t>(std::floor((1.0 - h) * double(n - 1) + 1e-9));
    return h > 0 ? std::min(e, n - 2) : e;
  };
  for (double L : {0.05, 0.3, 1.0, 5.0, 7.3, 100.0})
    for (double Ts : {0.01, 0.05, 0.1, 0.3})
      for (double h : {0.0, 1e-300, 1e-20, 0.05, 0.2, 0.5, 0.9}) {
        HullIdentifierOptions o;
        o.segment_length_s = L;
        o.holdout_fraction = h;
        const std::size_t steps =
            std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(L / Ts)));
        std::size_t n = 3;
        while (estimation_end(n, h) < steps) ++n;
        EXPECT_EQ(o.MinimumSamples(Ts), n) << "L " << L << " Ts " << Ts << " h " << h;
      }
  // Where the count would take minutes or never end: at once, and SIZE_MAX
  // when no log can be that long.
  HullIdentifierOptions o;
  o.segment_length_s = 1e9;
  EXPECT_EQ(o.MinimumSamples(0.05), std::size_t(25'000'000'001));
  o.segment_length_s = 4294967297.0;
  EXPECT_GT(o.MinimumSamples(0.05), std::size_t(1) << 36);
  for (double L : {1e19, 1e308}) {
    o.segment_length_s = L;
    EXPECT_EQ(o.MinimumSamples(0.05), std::numeric_limits<std::size_t>::max()) << L;
  }
  o.segment_length_s = 5.0;
  EXPECT_EQ(o.MinimumSamples(5e-11), std::size_t(125'000'000'001));  // t in ns read as s
  EXPECT_EQ(o.MinimumSamples(5e-320), std::numeric_limits<std::size_t>::max());
}

TEST(HullIdentification, TinyHoldoutKeepsOneSampleAndScaledTimeIsRejected) {
  // A positive hold-out fraction far below one sample keeps one sample.
  const IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
  HullIdentifierOptions o;
  o.holdout_fraction = 1e-300;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  EXPECT_EQ(r.samples_validation, 1);
  EXPECT_EQ(r.samples_estimation, static_cast<long>(log.size()) - 1);

  // t in nanoseconds read as seconds (Ts = 1e-10 s): a 5 s segment is 5e10 samples.
  IdentificationLog ns = log;
  for (double& t : ns.t) t *= 1e-9;
  try {
    IdentifyHull({ns}, HullIdentifierOptions{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("segment_length_s = 5 s"), std::string::npos) << m;
    EXPECT_NE(m.find("at least 62500000001"), std::string::npos) << m;  // Ts = 1e-10 s
  }
  HullIdentifierOptions huge;
  huge.segment_length_s = 1e308;
  try {
    IdentifyHull({log}, huge);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no log can be that long"), std::string::npos) << e.what();
  }
}

TEST(HullIdentification, AbsurdOrNonFiniteCellsAreRejectedNamingTheSample) {
  // One 1e308 in x: its square overflows the cost, and Ceres used to stop
  // on a garbage θ. Rejected up front, naming the channel, sample and value.
  for (double bad :
       {1e308, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
    log.z[17][0] = bad;
    try {
      IdentifyHull({log}, HullIdentifierOptions{});
      ADD_FAILURE() << "expected std::invalid_argument for " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("sample 17"), std::string::npos) << m;
      EXPECT_NE(m.find(": x = "), std::string::npos) << m;
    }
  }
  IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
  log.tau_b[3][2] = -1e200;
  EXPECT_THROW(IdentifyHull({log}, HullIdentifierOptions{}), std::invalid_argument);
}

TEST(HullIdentification, PositionsOnlyLogIdentifiesTheHull) {
  // Only the measured pose, as a real experiment often has: the velocities
  // are free initial states and the kinematics carry them to x, y, ψ.
  const HullParams truth = Cybership2Hull();
  ExperimentSpec spec;
  spec.measured = {true, true, true, false, false, false};
  const HullIdentificationResult r =
      IdentifyHull({MakeExperimentLog(spec)}, HullIdentifierOptions{});
  for (int i = 0; i < P; ++i)
    EXPECT_TRUE(RelNear(r.theta[i], truth[i], 0.005)) << HullParams::kNames[i];
  EXPECT_TRUE(std::isnan(r.nrmse_validation[3]));  // u is not fitted
}

TEST(HullIdentification, ConstantForceBiasIsIdentified) {
  // A log whose recorded τ misses a constant force (a current, a trim):
  // with `estimate_bias` the bias comes back and θ stays right.
  const HullParams truth = Cybership2Hull();
  IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
  const Eigen::Vector3d bias(0.2, -0.3, 0.05);
  for (Eigen::Vector3d& tau : log.tau_b) tau -= bias;
  HullIdentifierOptions o;
  o.estimate_bias = true;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(RelNear(r.bias[i], bias[i], 1e-3)) << i;
  for (int i = 0; i < P; ++i)
    EXPECT_TRUE(RelNear(r.theta[i], truth[i], 0.005)) << HullParams::kNames[i];
}

TEST(HullIdentification, RobustLossResistsOutliers) {
  // A pose-only fit where 2 % of the x and y samples are 50 σ outliers (a
  // GNSS glitch). The plain least squares is pulled by them; the Huber loss
  // (δ = 3 σ̂, σ̂ from the median absolute residual) much less.
  const HullParams truth = Cybership2Hull();
  ExperimentSpec spec;
  spec.T = 120.0;
  spec.noise = IssueNoise();
  spec.noise_seed = 21;
  IdentificationLog log = MakeExperimentLog(spec);
  Rng rng(77);
  for (Vec6d& z : log.z)
    if (rng.Uniform() < 0.02) {
      z[0] += (rng.Uniform() < 0.5 ? -50 : 50) * spec.noise[0];
      z[1] += (rng.Uniform() < 0.5 ? -50 : 50) * spec.noise[1];
    }
  const auto error = [&](const HullIdentificationResult& r) {
    double e = 0.0;
    for (int i = 0; i < P; ++i) e += RelError(r.theta, truth, i);
    return e;
  };
  HullIdentifierOptions o;
  o.use = {true, true, true, false, false, false};
  const double plain = error(IdentifyHull({log}, o));
  o.loss = IdentLoss::kHuber;
  const HullIdentificationResult robust = IdentifyHull({log}, o);
  RecordProperty("error_plain", testing::Sci(plain));
  RecordProperty("error_huber", testing::Sci(error(robust)));
  EXPECT_LT(error(robust), plain);
  for (int i = 0; i < 6; ++i)
    EXPECT_TRUE(RelNear(robust.theta[i], truth[i], 0.05)) << HullParams::kNames[i];
}

TEST(HullIdentification, InvalidInputsThrowNamingTheProblem) {
  IdentificationLog log = MakeExperimentLog(ExperimentSpec{});
  HullIdentifierOptions o;
  o.segment_length_s = 100.0;  // 60 s log: not one segment in 80 % of it
  try {
    IdentifyHull({log}, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
  o = HullIdentifierOptions{};
  o.holdout_fraction = 0.95;
  EXPECT_THROW(IdentifyHull({log}, o), std::invalid_argument);
  EXPECT_THROW(IdentifyHull({}, HullIdentifierOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace usvtune
