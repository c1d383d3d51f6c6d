// Hull identification (equations.md §13.3) from a poor start (issue 16
// point 5): the benchmark's start with every mass ×¼, every linear damping
// ×4 and the quadratic terms at 1 (each time constant 16× too short), on
// logs of the independent integration of testing/foreign_log_maker.h
// (τ_y = 0, no quadratic damping). Asserted: the fit converges within the
// default max_iterations from that start and from the equation-error
// one, and both land on the same optimum; a quadratic term on its bound 0
// is reported there from both. The 20 Hz noisy log fell into a wrong
// basin from this start before the coarse first fit (Yvv → 1e6,
// "rank-deficient"), and the clean 10 Hz log hit max_iterations from
// either start before the bounds became an active set.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "optimizers/identification/solver/hull_identifier.h"
#include "testing/foreign_log_maker.h"

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;

HullIdentifierOptions PoorStart(const HullParams& truth) {
  HullIdentifierOptions o;
  o.threads = 1;
  for (int i = 0; i < P; ++i) o.initial[i] = i < 3 ? 0.25 * truth[i] : i < 6 ? 4 * truth[i] : 1.0;
  return o;
}

void ExpectConverged(const HullIdentificationResult& r, const std::string& what) {
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << what << ": " << r.failure_message;
  EXPECT_EQ(r.summary.status, HullIdentificationSummary::Status::kConverged) << what;
}

// Both fits stop where a step changes the cost by less than
// function_tolerance = 1e-10 of it. Near the optimum the cost is
// ½ Σ r² ≈ N/2 plus ½ δᵀ Σ⁻¹ δ for a parameter offset δ, so two stops of
// the same optimum differ by δ with ½ (δ/std)² ≲ 1e-10 · N/2, i.e.
// |δ| ≲ 1e-5 √N std ≈ 1e-3 std for the N ≈ 10⁴ residuals here. 0.05 std
// leaves a margin of 50, and a different basin is many std away (the
// wrong one of the 20 Hz log: m22 ×6).
void ExpectSameOptimum(const HullIdentificationResult& good, const HullIdentificationResult& poor,
                       const std::string& what) {
  ASSERT_TRUE(good.summary.covariance_ok && poor.summary.covariance_ok) << what;
  for (int i = 0; i < P; ++i) {
    const char* name = HullParams::kNames[i].data();
    EXPECT_EQ(good.at_bound[i], poor.at_bound[i]) << what << ": " << name;
    if (good.at_bound[i]) continue;
    EXPECT_LE(std::abs(poor.theta[i] - good.theta[i]), 0.05 * good.std_dev[i])
        << what << ": " << name << " poor " << poor.theta[i] << ", good " << good.theta[i] << " +- "
        << good.std_dev[i];
  }
}

TEST(PoorStartIdentification, NoisyLogsReachTheOptimumOfTheGoodStart) {
  const HullParams truth = testing::ForeignTruth();
  for (const double rate : {10.0, 20.0}) {
    const IdentificationLog log = testing::MakeForeignLog(truth, rate, 120.0, 1.0, 7);
    HullIdentifierOptions good_options;
    good_options.threads = 1;
    const std::string what = std::to_string(int(rate)) + " Hz";
    const HullIdentificationResult good = IdentifyHull({log}, good_options);
    const HullIdentificationResult poor = IdentifyHull({log}, PoorStart(truth));
    ExpectConverged(good, what + " good start");
    ExpectConverged(poor, what + " poor start");
    ExpectSameOptimum(good, poor, what);
  }
}

TEST(PoorStartIdentification, CleanLogConvergesWithinTheDefaultIterations) {
  // A clean log is fitted to the RK4 discretization error between the
  // log's 1 ms steps and the fit's 0.1 s ones (below 1e-5 relative,
  // tests/identification_foreign_log_test.cc): from either start the masses
  // and linear damping within 1e-4 of the truth, and of each other.
  const HullParams truth = testing::ForeignTruth();
  const IdentificationLog log = testing::MakeForeignLog(truth, 10.0, 120.0, 0.0, 1);
  HullIdentifierOptions good_options;
  good_options.threads = 1;
  const HullIdentificationResult good = IdentifyHull({log}, good_options);
  const HullIdentificationResult poor = IdentifyHull({log}, PoorStart(truth));
  ExpectConverged(good, "clean, good start");
  ExpectConverged(poor, "clean, poor start");
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(good.theta[i] / truth[i], 1.0, 1e-4) << HullParams::kNames[i];
    EXPECT_NEAR(poor.theta[i] / truth[i], 1.0, 1e-4) << HullParams::kNames[i];
  }
}

}  // namespace
}  // namespace usvtune
