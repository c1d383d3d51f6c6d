// Hull draws (analysis/hull_draws.h, equations.md §17): the draws have the
// requested mean and covariance within the sampling error of N draws, draw
// i does not depend on N, non-physical draws are rejected and counted, and
// a covariance that cannot be factored is an error naming its parameters.
#include "analysis/hull_draws.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;

HullDistribution Correlated(double relative_std) {
  const HullParams mean = PaperHull();
  std::array<double, P> std{};
  for (int i = 0; i < P; ++i) std[i] = relative_std * mean[i];
  HullCovariance r = HullCovariance::Identity();
  // Mass and linear damping of the same DOF correlate, as in a fit.
  for (const auto& [i, j, rho] : {std::tuple{0, 3, 0.6}, {1, 4, -0.4}, {2, 5, 0.8}, {3, 6, -0.5}}) {
    r(i, j) = rho;
    r(j, i) = rho;
  }
  return HullDistribution::FromStdAndCorrelation(mean, std, r);
}

TEST(HullDraws, HaveTheRequestedMeanAndCovariance) {
  const HullDistribution d = Correlated(0.05);  // P(θ_j ≤ 0) ≈ 1e-88: no rejection
  constexpr long kN = 20000;
  const HullDraws draws = DrawHulls(d, 7, kN);
  ASSERT_EQ(draws.rejected, 0);
  Eigen::Matrix<double, P, 1> mean = Eigen::Matrix<double, P, 1>::Zero();
  for (const HullParams& t : draws.theta)
    for (int i = 0; i < P; ++i) mean[i] += t[i] / kN;
  HullCovariance cov = HullCovariance::Zero();
  for (const HullParams& t : draws.theta)
    for (int i = 0; i < P; ++i)
      for (int j = 0; j < P; ++j) cov(i, j) += (t[i] - mean[i]) * (t[j] - mean[j]) / (kN - 1);
  const HullCovariance& s = d.covariance;
  for (int i = 0; i < P; ++i) {
    // Sample mean: std σ_i/√N; sample covariance of a normal: variance
    // (Σ_ii Σ_jj + Σ_ij²)/N. Five standard errors: a false alarm over the
    // 54 distinct checks has probability below 1e-4.
    EXPECT_NEAR(mean[i], d.mean[i], 5 * std::sqrt(s(i, i) / kN)) << HullParams::kNames[i];
    for (int j = 0; j <= i; ++j)
      EXPECT_NEAR(cov(i, j), s(i, j), 5 * std::sqrt((s(i, i) * s(j, j) + s(i, j) * s(i, j)) / kN))
          << HullParams::kNames[i] << ", " << HullParams::kNames[j];
  }
}

TEST(HullDraws, DrawIDependsOnTheSeedAndIOnly) {
  const HullDistribution d = Correlated(0.1);
  const HullDraws few = DrawHulls(d, 3, 10), many = DrawHulls(d, 3, 200);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < P; ++j) EXPECT_EQ(few.theta[i][j], many.theta[i][j]);
  const HullSampler sampler(d);
  EXPECT_EQ(sampler.Draw(3, 150).theta[0], many.theta[150][0]);
  EXPECT_NE(sampler.Draw(4, 150).theta[0], many.theta[150][0]);
}

TEST(HullDraws, NonPhysicalDrawsAreRejectedAndCounted) {
  HullDistribution d = Correlated(0.0);
  d.covariance(3, 3) = d.mean[3] * d.mean[3];  // Xu: std = mean, P(Xu ≤ 0) = Φ(−1) = 0.159
  constexpr long kN = 4000;
  const HullDraws draws = DrawHulls(d, 11, kN);
  for (const HullParams& t : draws.theta) {
    EXPECT_GT(t.Xu, 0);
    EXPECT_EQ(t.m11, d.mean.m11);  // zero variance: never drawn
  }
  // Rejections before each accepted draw are geometric with mean p/(1 − p).
  const double p = 0.5 * std::erfc(1.0 / std::sqrt(2.0)), expected = kN * p / (1 - p);
  const double sd = std::sqrt(kN * p) / (1 - p);  // its std over kN draws
  EXPECT_NEAR(double(draws.rejected), expected, 5 * sd);
}

TEST(HullDraws, MoreThanHalfRejectedIsAnError) {
  HullDistribution d = Correlated(0.0);
  for (const int i : {3, 4})
    d.covariance(i, i) = 25 * d.mean[i] * d.mean[i];  // Φ(0.2)² ≈ 0.34 kept
  try {
    DrawHulls(d, 1, 200);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too wide for this model"), std::string::npos) << e.what();
  }
}

TEST(HullDraws, ACovarianceThatIsNotPositiveDefiniteIsNamed) {
  HullDistribution d = Correlated(0.1);
  // ρ(m11, Xu) = 0.6 with ρ(m11, Xuu) = 0.9 and ρ(Xu, Xuu) = −0.9: no such
  // correlation matrix exists.
  const auto set = [&](int i, int j, double rho) {
    d.covariance(i, j) = d.covariance(j, i) =
        rho * std::sqrt(d.covariance(i, i) * d.covariance(j, j));
  };
  set(0, 6, 0.9);
  set(3, 6, -0.9);
  std::string error;
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_NE(error.find("not positive definite"), std::string::npos) << error;
  EXPECT_THROW(HullSampler{d}, std::invalid_argument);
  d = Correlated(0.1);
  d.mean.Yv = -1;
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_EQ(error, "mean.Yv: -1 must be > 0");
}

}  // namespace
}  // namespace usvtune
