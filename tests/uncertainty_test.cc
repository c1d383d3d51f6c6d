// Uncertainty draws (analysis/uncertainty.h, equations.md §17.1): draw i
// depends on (seed, i) alone, each quantity on its own sub-stream; the
// uniform and normal factors have the requested mean and variance within
// the sampling error of N draws; the controller keeps θ̂ unless told to take
// the draw; a bad spec names its field.
#include "analysis/uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "core/sim/paper_scenario.h"

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;

Distribution Uniform(double lo, double hi) { return {Distribution::Kind::kUniform, lo, hi}; }
Distribution Normal(double mean, double std) { return {Distribution::Kind::kNormal, mean, std}; }

HullDistribution Hull(double relative_std) {
  HullDistribution d;
  d.mean = PaperHull();
  for (int i = 0; i < P; ++i) d.covariance(i, i) = std::pow(relative_std * d.mean[i], 2);
  return d;
}

UncertaintySpec FullSpec(long n) {
  UncertaintySpec s;
  s.samples = n;
  s.seed = 11;
  s.hull = Hull(0.05);
  s.plant_scale = Uniform(0.8, 1.2);
  s.disturbance_amplitude = Normal(1.0, 0.1);
  s.disturbance_frequency = Uniform(0.9, 1.1);
  s.disturbance_direction = Normal(0.0, 0.2);
  s.noise_level = Uniform(0.5, 2.0);
  s.b0 = Normal(1.0, 0.05);
  return s;
}

Scenario Base() {
  Scenario s = PaperScenario();
  s.noise.std = Eigen::Vector3d(0.01, 0.01, 0.001);
  return s;
}

const SinusoidDisturbance& Sinusoid(const Scenario& s) {
  for (const DisturbanceTerm& t : s.disturbances)
    if (const auto* d = std::get_if<SinusoidDisturbance>(&t)) return *d;
  throw std::logic_error("no sinusoid");
}

void ExpectSameDraw(const Scenario& a, const Scenario& b) {
  for (int j = 0; j < P; ++j) {
    EXPECT_EQ(a.plant[j], b.plant[j]) << HullParams::kNames[j];
    EXPECT_EQ(a.nominal[j], b.nominal[j]) << HullParams::kNames[j];
  }
  EXPECT_EQ(Sinusoid(a).amplitude, Sinusoid(b).amplitude);
  EXPECT_EQ(Sinusoid(a).omega, Sinusoid(b).omega);
  EXPECT_EQ(a.noise.std, b.noise.std);
  EXPECT_EQ(a.noise.seed, b.noise.seed);
  EXPECT_EQ(a.controller.adrc.b0, b.controller.adrc.b0);
}

TEST(Uncertainty, DrawIDoesNotDependOnTheCampaignSize) {
  const Scenario base = Base();
  const std::vector<Scenario> small = DrawScenarios(base, FullSpec(10), nullptr);
  const std::vector<Scenario> large = DrawScenarios(base, FullSpec(100), nullptr);
  ASSERT_EQ(small.size(), 10u);
  ASSERT_EQ(large.size(), 100u);
  ExpectSameDraw(small[7], large[7]);
  ExpectSameDraw(small[7], DrawScenario(base, FullSpec(1), 7, nullptr));
  ExpectSameDraw(DrawScenarios(base, FullSpec(10), nullptr)[3], small[3]);  // deterministic
  EXPECT_NE(small[7].plant.m11, small[8].plant.m11);
  EXPECT_NE(small[7].noise.seed, small[8].noise.seed);  // a new noise realisation per run
}

TEST(Uncertainty, AddingADistributionDoesNotShiftTheOthers) {
  UncertaintySpec one;
  one.samples = 20;
  one.plant_scale = Uniform(0.5, 1.5);
  UncertaintySpec more = one;
  more.b0 = Normal(1.0, 0.1);
  more.disturbance_amplitude = Uniform(0.5, 2.0);
  const Scenario base = Base();
  const std::vector<Scenario> a = DrawScenarios(base, one, nullptr);
  const std::vector<Scenario> b = DrawScenarios(base, more, nullptr);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].plant.m22, b[i].plant.m22);
    EXPECT_EQ(a[i].controller.adrc.b0, base.controller.adrc.b0);
    EXPECT_NE(b[i].controller.adrc.b0, base.controller.adrc.b0);
  }
}

// Sample mean and variance of `x` against the distribution's, each within
// 4 standard errors: σ/√N for the mean, √((μ4 − σ⁴)/N) for the variance.
void ExpectMoments(const std::vector<double>& x, const Distribution& d, double mu4) {
  const double n = static_cast<double>(x.size());
  double mean = 0.0, var = 0.0;
  for (double v : x) mean += v / n;
  for (double v : x) var += (v - mean) * (v - mean) / (n - 1);
  const double sigma2 = d.Variance();
  EXPECT_NEAR(mean, d.Mean(), 4.0 * std::sqrt(sigma2 / n));
  EXPECT_NEAR(var, sigma2, 4.0 * std::sqrt((mu4 - sigma2 * sigma2) / n));
}

TEST(Uncertainty, FactorsHaveTheRequestedMeanAndVariance) {
  UncertaintySpec spec;
  spec.samples = 4000;
  spec.seed = 5;
  spec.plant_scale = Uniform(0.8, 1.2);
  spec.disturbance_amplitude = Normal(1.0, 0.1);  // P(x ≤ 0) ≈ 8e-24: no redraw
  spec.disturbance_direction = Normal(0.3, 0.5);
  const Scenario base = Base();
  long rejected = -1;
  const std::vector<Scenario> draws = DrawScenarios(base, spec, &rejected);
  EXPECT_EQ(rejected, 0);
  std::vector<double> scale, amplitude;
  for (const Scenario& s : draws) {
    scale.push_back(s.plant.Xu / base.plant.Xu);
    EXPECT_NEAR(s.plant.m33 / base.plant.m33, scale.back(), 1e-12);  // one factor for all
    amplitude.push_back(Sinusoid(s).amplitude[0] / Sinusoid(base).amplitude[0]);
  }
  ExpectMoments(scale, *spec.plant_scale, std::pow(0.4, 4) / 80.0);
  ExpectMoments(amplitude, *spec.disturbance_amplitude, 3.0 * std::pow(0.1, 4));
}

TEST(Uncertainty, ControllerKeepsTheIdentifiedMeanUnlessDrawn) {
  UncertaintySpec spec = FullSpec(5);
  Scenario base = Base();
  base.nominal.m11 *= 3.0;  // neither θ̂ nor the draw
  for (const Scenario& s : DrawScenarios(base, spec, nullptr)) {
    for (int j = 0; j < P; ++j) EXPECT_EQ(s.nominal[j], spec.hull->mean[j]);
    EXPECT_NE(s.plant.m11, spec.hull->mean.m11);
  }
  spec.controller_model = UncertaintySpec::ControllerModel::kDrawn;
  for (const Scenario& s : DrawScenarios(base, spec, nullptr))
    for (int j = 0; j < P; ++j) EXPECT_EQ(s.nominal[j], s.plant[j]);
  // Without a hull the controller keeps the base's model.
  spec.hull.reset();
  spec.controller_model = UncertaintySpec::ControllerModel::kNominal;
  for (const Scenario& s : DrawScenarios(base, spec, nullptr))
    EXPECT_EQ(s.nominal.m11, base.nominal.m11);
}

TEST(Uncertainty, NormalScaleFactorsAtOrBelowZeroAreRedrawnAndCounted) {
  UncertaintySpec spec;
  spec.samples = 2000;
  spec.b0 = Normal(1.0, 1.0);  // P(x ≤ 0) = Φ(−1) = 0.1587
  long rejected = 0;
  const std::vector<Scenario> draws = DrawScenarios(Base(), spec, &rejected);
  for (const Scenario& s : draws) EXPECT_GT(s.controller.adrc.b0, 0.0);
  // Redraws per kept draw: geometric, mean p / (1 − p); 4 standard errors.
  const double p = 0.15865525393145707, n = 2000.0;
  const double mean = p / (1 - p), sd = std::sqrt(p) / (1 - p);
  EXPECT_NEAR(rejected / n, mean, 4.0 * sd / std::sqrt(n));
}

TEST(Uncertainty, NonPhysicalHullsAreRedrawnAndTooManyAreAnError) {
  UncertaintySpec spec;
  spec.samples = 2000;
  spec.hull = Hull(0.3);  // P(some θ_j ≤ 0) = 1 − (1 − Φ(−1/0.3))⁹ ≈ 3.9e-3
  long rejected = 0;
  for (const Scenario& s : DrawScenarios(Base(), spec, &rejected))
    for (int j = 0; j < P; ++j) EXPECT_GT(s.plant[j], 0.0);
  EXPECT_GT(rejected, 0);
  EXPECT_LT(rejected, 40);  // mean ≈ 7.8, Poisson-like: 40 is > 10 σ away
  spec.hull = Hull(0.8);  // P(all θ_j > 0) = (1 − Φ(−1.25))⁹ ≈ 0.37: most draws rejected
  spec.samples = 200;
  try {
    DrawScenarios(Base(), spec, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too wide"), std::string::npos) << e.what();
  }
}

TEST(Uncertainty, DisturbanceFactorsReachEveryTerm) {
  Scenario base = Base();
  WindOptions wind;
  wind.speed_m_s = 4.0;
  WaveOptions wave;
  base.disturbances.push_back(wind);
  base.disturbances.push_back(wave);
  UncertaintySpec spec;
  spec.samples = 1;
  spec.disturbance_amplitude = Uniform(2.0, 2.0);
  spec.disturbance_frequency = Uniform(1.5, 1.5);
  spec.disturbance_direction = Uniform(0.25, 0.25);
  spec.wave_height = Uniform(3.0, 3.0);
  const Scenario s = DrawScenarios(base, spec, nullptr)[0];
  EXPECT_EQ(Sinusoid(s).amplitude, 2.0 * Sinusoid(base).amplitude);
  EXPECT_EQ(Sinusoid(s).omega, 1.5 * Sinusoid(base).omega);
  const auto& w = std::get<WindOptions>(s.disturbances[2]);
  EXPECT_DOUBLE_EQ(w.speed_m_s * w.speed_m_s, 2.0 * 16.0);  // force ∝ V²
  EXPECT_DOUBLE_EQ(w.direction_rad, 0.25);
  const auto& v = std::get<WaveOptions>(s.disturbances[3]);
  EXPECT_DOUBLE_EQ(v.hs_m, 3.0 * wave.hs_m);
  EXPECT_DOUBLE_EQ(v.tp_s, wave.tp_s / 1.5);
  EXPECT_EQ(v.gain, 2.0 * wave.gain);
}

TEST(Uncertainty, BadSpecsNameTheirField) {
  const auto message = [](const UncertaintySpec& s) {
    std::string e;
    EXPECT_FALSE(s.IsValid(&e));
    EXPECT_THROW(DrawScenarios(Base(), s, nullptr), std::invalid_argument);
    return e;
  };
  UncertaintySpec s;
  s.samples = 0;
  EXPECT_NE(message(s).find("samples"), std::string::npos);
  s = {};
  s.plant_scale = Uniform(1.2, 0.8);
  EXPECT_NE(message(s).find("plant_scale"), std::string::npos);
  s = {};
  s.noise_level = Normal(1.0, -0.1);
  EXPECT_NE(message(s).find("noise_level"), std::string::npos);
  s = {};
  s.b0 = Uniform(0.0, 1.0);  // a scale factor of 0 is not a controller
  EXPECT_NE(message(s).find("b0"), std::string::npos);
  s = {};
  s.hull = Hull(0.1);
  s.hull->covariance(0, 1) = s.hull->covariance(1, 0) = 2.0 * s.hull->covariance(0, 0);
  s.hull->covariance(1, 1) = s.hull->covariance(0, 0);
  EXPECT_NE(message(s).find("hull.covariance"), std::string::npos);
  s = {};
  s.disturbance_direction = Normal(0.0, 1.0);  // an offset may be negative
  EXPECT_TRUE(s.IsValid(nullptr));
}

}  // namespace
}  // namespace usvtune
