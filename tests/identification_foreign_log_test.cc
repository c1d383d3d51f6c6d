// Hull identification (equations.md §13) on logs that usvtune did not make
// (issue 16): the Fossen 3-DOF model integrated by its own RK4 at 100
// substeps per sample (testing/foreign_log_maker.h, independent of
// core/sim), sampled at 10 Hz (or 5 Hz), with τ_y = 0 (sway excited only
// through the m11 u r coupling) and a hull without quadratic damping,
// clean and with the sensor noise. Asserted: the fit converges
// from the equation-error start; a segment whose θ has a time constant
// below the sample interval still evaluates finite; the quadratic terms
// end on their bound 0 and the others still get std and intervals; the
// noisy estimates lie within 3 reported std of the truth; an unconverged
// solve is a failure; 0 is a valid fixed damping; per-coefficient bounds.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "optimizers/identification/shooting_residual.h"
#include "optimizers/identification/solver/hull_identifier.h"
#include "testing/foreign_log_maker.h"

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;

using testing::ForeignTruth;
using testing::kForeignNoise;
using testing::MakeForeignLog;

HullIdentifierOptions Options() {
  HullIdentifierOptions o;
  o.threads = 1;
  // A clean log is fitted exactly: the poorly excited quadratic terms then
  // creep to their bound along a flat valley for 100–135 iterations
  // (RESULTS.md, "Identification on foreign logs"), right at the default
  // limit of 100 per fit, where the last bits of a build decide the outcome
  // (the sanitizer build stopped at the limit). These tests are about where
  // the fit lands, not how fast, so they allow more.
  o.max_iterations = 300;
  return o;
}

TEST(ForeignLogIdentification, CleanTenHertzLogWithoutQuadraticDamping) {
  // The log's integrator (h = 1 ms) and the fit's (one RK4 step per 0.1 s)
  // differ by RK4's global error, ~ (h λ)⁴ / 120 relative with h λ ≤ 0.18
  // (the sway rate 1.8 /s): below 1e-5. The optimum moves by about that
  // much, so 1e-3 relative (the "four digits") has a margin of 100.
  const HullParams truth = ForeignTruth();
  const IdentificationLog log = MakeForeignLog(truth, 10.0, 300.0, 0.0, 1);
  const HullIdentificationResult r = IdentifyHull({log}, Options());
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << r.failure_message << "\n"
                                              << r.summary.BriefReport();
  EXPECT_EQ(r.summary.status, HullIdentificationSummary::Status::kConverged);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(r.theta[i] / truth[i], 1.0, 1e-3) << HullParams::kNames[i];
  // Its residuals are that discretization error, not noise: an exact fit
  // (equations.md §13.5), whose std do not measure the error to the truth.
  EXPECT_TRUE(r.exact_fit);
  // Xuu, Yvv, Nrr: the optimum is at or within the discretization error of 0.
  // Relative to the linear term at the largest speeds (≤ 1 m/s, 0.3 m/s,
  // 0.2 rad/s), a quadratic term of 1e-3 · D / speed would be the 1e-3
  // above; either it is on the bound or below that.
  const std::array<double, 3> speed = {1.0, 0.3, 0.2};
  for (int i = 6; i < P; ++i) {
    EXPECT_LE(r.theta[i], 1e-3 * truth[i - 3] / speed[i - 6]) << HullParams::kNames[i];
    if (r.at_bound[i]) {
      EXPECT_EQ(r.flag[i], "at bound");
      EXPECT_EQ(r.theta[i], 0.0);
    }
  }
  // Every parameter off its bound still gets its std and interval.
  ASSERT_TRUE(r.summary.covariance_ok) << r.summary.BriefReport();
  for (int i = 0; i < P; ++i)
    if (!r.at_bound[i]) {
      EXPECT_TRUE(std::isfinite(r.std_dev[i]) && r.std_dev[i] >= 0) << HullParams::kNames[i];
      EXPECT_LE(r.lower95[i], r.theta[i]);
      EXPECT_GE(r.upper95[i], r.theta[i]);
    }
}

// The noisy fits: within 3 reported std of the truth for the masses and the
// linear damping (all excited); a quadratic term is on its bound, or 0 lies
// within 3 std of it. For a calibrated std each check fails with
// probability 0.27 %; over 9 parameters and the logs below, well under 10 %
// for the test, and the seeds are fixed.
void ExpectWithinThreeStd(const HullIdentificationResult& r, const HullParams& truth,
                          const std::string& what) {
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << what << ": " << r.failure_message;
  ASSERT_TRUE(r.summary.covariance_ok) << what;
  for (int i = 0; i < P; ++i) {
    if (r.fixed[i]) continue;
    if (r.at_bound[i]) {
      EXPECT_GE(i, 6) << what << ": " << HullParams::kNames[i] << " at a bound";
      continue;
    }
    EXPECT_GT(r.std_dev[i], 0) << what << ": " << HullParams::kNames[i];
    EXPECT_LE(std::abs(r.theta[i] - truth[i]), 3 * r.std_dev[i])
        << what << ": " << HullParams::kNames[i] << " = " << r.theta[i] << " ± " << r.std_dev[i]
        << ", truth " << truth[i];
  }
}

TEST(ForeignLogIdentification, NoisyTenHertzLogLandsWithinThreeStd) {
  const HullParams truth = ForeignTruth();
  for (const double scale : {0.25, 1.0}) {
    const IdentificationLog log = MakeForeignLog(truth, 10.0, 300.0, scale, 7);
    const HullIdentificationResult r = IdentifyHull({log}, Options());
    ExpectWithinThreeStd(r, truth, "noise x" + std::to_string(scale));
    EXPECT_FALSE(r.exact_fit);  // noise 1e3 above the discretization error
    // The start is integrable: no time constant below the floor of
    // kMinTimeConstantSamples sample intervals.
    for (int i = 0; i < 3; ++i)
      EXPECT_GE(r.initial[i] / (r.initial[3 + i] + 1e-300), kMinTimeConstantSamples * 0.1 - 1e-12)
          << HullParams::kNames[i];
  }
}

TEST(ForeignLogIdentification, FiveHertzNoisyLogConverges) {
  const HullParams truth = ForeignTruth();
  const IdentificationLog log = MakeForeignLog(truth, 5.0, 300.0, 1.0, 3);
  ExpectWithinThreeStd(IdentifyHull({log}, Options()), truth, "5 Hz");
}

TEST(ForeignLogIdentification, SegmentWithTimeConstantBelowTheSampleIntervalIsFinite) {
  // m11 = 0.05 with Xu = 2 is a 0.025 s time constant, a quarter of the
  // 0.1 s sample interval: one RK4 step per sample has h λ = 4 > 2.785
  // and diverges (|1 − hλ + (hλ)²/2 − (hλ)³/6 + (hλ)⁴/24| = 5 per step,
  // 5^50 over the segment). With the substeps from the current θ
  // (StableSubsteps: h λ ≤ 1, amplification ≤ 0.375) the evaluation is
  // finite, so Ceres can take the step instead of stopping at iteration 0.
  const IdentificationLog log = MakeForeignLog(ForeignTruth(), 10.0, 20.0, 1.0, 7);
  ShootingWeights w;
  for (int c = 0; c < kIdentChannels; ++c) {
    w.inv_sigma[c] = 1.0 / kForeignNoise[c];
    w.inv_continuity[c] = 10.0 / kForeignNoise[c];
  }
  ShootingSegment seg;
  seg.log = &log;
  seg.i0 = 0;
  seg.i1 = 50;
  seg.has_next = false;
  seg.used.fill(true);
  seg.weights = &w;
  seg.max_dt = 0.1;
  seg.max_speed = Eigen::Vector3d(1.0, 0.3, 0.2);
  HullParams fast = ForeignTruth();
  fast.m11 = 0.05;
  EXPECT_GT(StableSubsteps(fast, seg.max_speed, 0.1, 1), 4);
  EXPECT_EQ(StableSubsteps(ForeignTruth(), seg.max_speed, 0.1, 1), 1);  // the log's own hull
  std::array<double, P> q;
  for (int i = 0; i < P; ++i) q[i] = BlockValue(i, fast[i]);
  std::array<double, 6> s0;
  for (int i = 0; i < 6; ++i) s0[i] = log.z[0][i];
  std::vector<double> res(seg.num_residuals());
  const ShootingResidual<false, false> adaptive(seg);
  ASSERT_TRUE(adaptive(q.data(), s0.data(), res.data()));
  for (double e : res) ASSERT_TRUE(std::isfinite(e));
  // The same with the substeps held at 1 (a huge max_dt claim is not
  // needed: a zero max_speed and a zero max_dt give 1 substep) diverges,
  // and the functor says so instead of returning NaN.
  seg.max_dt = 0.0;
  const ShootingResidual<false, false> fixed_one(seg);
  EXPECT_FALSE(fixed_one(q.data(), s0.data(), res.data()));
}

TEST(ForeignLogIdentification, UnconvergedSolveIsAFailure) {
  // One iteration cannot reach the optimum from the start: the result
  // must not pass for a hull.
  const IdentificationLog log = MakeForeignLog(ForeignTruth(), 10.0, 120.0, 1.0, 5);
  HullIdentifierOptions o = Options();
  o.max_iterations = 1;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  EXPECT_EQ(r.summary.status, HullIdentificationSummary::Status::kNoConvergence);
  EXPECT_EQ(r.failure, HullFitFailure::kSolver);
  EXPECT_NE(r.failure_message.find("max_iterations"), std::string::npos) << r.failure_message;
}

TEST(ForeignLogIdentification, FixedZeroDampingIsAccepted) {
  // A user who knows there is no quadratic damping says so with 0.
  const HullParams truth = ForeignTruth();
  const IdentificationLog log = MakeForeignLog(truth, 10.0, 300.0, 1.0, 9);
  HullIdentifierOptions o = Options();
  for (int i = 6; i < P; ++i) o.fixed[i] = 0.0;
  std::string why;
  ASSERT_TRUE(o.IsValid(&why)) << why;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  ExpectWithinThreeStd(r, truth, "fixed quadratic 0");
  for (int i = 6; i < P; ++i) {
    EXPECT_EQ(r.theta[i], 0.0);
    EXPECT_EQ(r.flag[i], "fixed");
  }
  o.fixed[0] = 0.0;  // a mass must stay > 0
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "fixed.m11: 0 must be > 0");
}

TEST(ForeignLogIdentification, PerCoefficientBoundsHold) {
  // An upper bound below the optimum: Xu ends on it, reported at bound,
  // and the rest still have a covariance.
  const IdentificationLog log = MakeForeignLog(ForeignTruth(), 10.0, 300.0, 1.0, 7);
  HullIdentifierOptions o = Options();
  o.upper[3] = 1.5;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << r.failure_message;
  EXPECT_TRUE(r.at_bound[3]);
  EXPECT_NEAR(r.theta[3], 1.5, 1e-9);
  EXPECT_EQ(r.flag[3], "at bound");
  EXPECT_TRUE(r.summary.covariance_ok);
  EXPECT_TRUE(std::isfinite(r.std_dev[0]) && r.std_dev[0] > 0);
}

}  // namespace
}  // namespace usvtune
