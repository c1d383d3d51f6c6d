// The equation-error start's automatic derivative window (equations.md
// §13.2, optimizers/identification/savitzky_golay.h): the noise estimate
// from third differences, the window rule V(m) = σ̂²‖c_m‖²/Ts² ≤ ρ·S² and
// how the window scales with the noise and the sample rate, and the start
// it gives on the foreign logs of issue 16 (testing/foreign_log_maker.h)
// against the fixed 3 s window it replaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "optimizers/identification/equation_error.h"
#include "optimizers/identification/savitzky_golay.h"
#include "testing/foreign_log_maker.h"

namespace usvtune {
namespace {

constexpr double kPi = std::numbers::pi;

// y = A sin(ωt) + white noise of std σ, sampled at `rate` for T seconds
// (the test's own generator).
std::vector<double> NoisySine(double rate, double T, double sigma, std::uint64_t seed) {
  testing::Xorshift rng;
  rng.s ^= seed * 0x9E3779B97F4A7C15ull;
  const auto n = static_cast<std::size_t>(std::lround(T * rate)) + 1;
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k)
    y[k] = std::sin(2 * kPi / 20.0 * double(k) / rate) + sigma * rng.Normal();
  return y;
}

double SumSquares(const std::vector<double>& c) {
  double s = 0.0;
  for (double v : c) s += v * v;
  return s;
}

TEST(SavitzkyGolayWindow, NoiseStdFromThirdDifferences) {
  // 4,001 samples: the MAD's relative standard error for normal data is
  // ≈ 1.17/√n ≈ 2 % (a little more for the correlated differences), so
  // 10 % is ~4 standard errors. The sine's own Δ³ (ω³Ts³ ≈ 3e-5 at 10 Hz)
  // is far below every σ tested.
  for (double sigma : {0.003, 0.01, 0.05}) {
    const std::vector<double> y = NoisySine(10.0, 400.0, sigma, 3);
    EXPECT_NEAR(DifferenceNoiseStd(y) / sigma, 1.0, 0.10) << sigma;
  }
  // No noise: only the signal's Δ³, orders of magnitude below.
  EXPECT_LT(DifferenceNoiseStd(NoisySine(10.0, 400.0, 0.0, 3)), 1e-4);
}

TEST(SavitzkyGolayWindow, IsTheFirstWindowWhoseNoiseIsRhoOfTheSignal) {
  // With the true σ and the sine's derivative variance S² = (Aω)²/2 the
  // rule picks the first grid m with σ²‖c_m‖²/Ts² ≤ ρ (S² + small
  // smoothing loss); σ̂ within ~5 % moves V by ~10 %, i.e. at most one
  // grid step (ratio 1.5, V ∝ m⁻³: 3.4×).
  const double rate = 10.0, Ts = 1.0 / rate, sigma = 0.01, rho = 0.05;
  const std::vector<double> y = NoisySine(rate, 600.0, sigma, 5);
  const double S2 = 0.5 * std::pow(2 * kPi / 20.0, 2);
  int expected = 0;
  for (int m = 2; m <= 300; m = std::max(m + 1, static_cast<int>(std::lround(1.5 * m))))
    if (sigma * sigma * SumSquares(SavitzkyGolayCentreWeights(m, 3, 1)) / (Ts * Ts) <= rho * S2) {
      expected = m;
      break;
    }
  ASSERT_GT(expected, 2);
  const SavitzkyGolayWindow w = ChooseSavitzkyGolayWindow(y, Ts, 3, 1, 2, 300, rho);
  EXPECT_GE(w.half_window, std::lround(expected / 1.5) - 1);
  EXPECT_LE(w.half_window, std::lround(expected * 1.5) + 1);
  EXPECT_LE(w.noise_ratio, rho);
}

TEST(SavitzkyGolayWindow, GrowsWithTheNoiseAndShrinksWithTheRate) {
  // V = σ²‖c_m‖²/Ts² ≈ C σ² Ts / W³ for a window of W = m Ts seconds (a
  // cubic's first derivative: ‖c_m‖² ∝ m⁻³), so the rule's window is
  // W ∝ (σ² Ts / ρS²)^(1/3): ×4^(2/3) ≈ 2.5 for 4× the noise, and ×10^(−1/3)
  // ≈ 0.46 from 10 Hz to 100 Hz. The grid (ratio 1.5) can move each end
  // by up to a step: asserted > 1.6 and < 0.75.
  const auto window_s = [](double rate, double sigma) {
    const std::vector<double> y = NoisySine(rate, 600.0, sigma, 11);
    const int m_max = static_cast<int>(0.05 * y.size());
    return ChooseSavitzkyGolayWindow(y, 1.0 / rate, 3, 1, 2, m_max, kMaxDerivativeNoiseRatio)
               .half_window /
           rate;
  };
  const double w10 = window_s(10.0, 0.01), w10_noisy = window_s(10.0, 0.04);
  const double w100 = window_s(100.0, 0.01);
  EXPECT_GT(w10_noisy / w10, 1.6) << w10 << " s, " << w10_noisy << " s";
  EXPECT_LT(w100 / w10, 0.75) << w10 << " s, " << w100 << " s";
  // No noise: the shortest window (5 samples).
  const std::vector<double> clean = NoisySine(10.0, 600.0, 0.0, 11);
  EXPECT_EQ(ChooseSavitzkyGolayWindow(clean, 0.1, 3, 1, 2, 300, 0.05).half_window, 2);
}

// The start on a 120 s, 10 Hz foreign log: the masses and linear damping'
// relative errors, automatic window or a fixed one.
std::array<double, 6> StartErrors(double noise, std::optional<double> window_s) {
  const HullParams truth = testing::ForeignTruth();
  const IdentificationLog log = testing::MakeForeignLog(truth, 10.0, 120.0, noise, 7);
  SmoothingOptions so;
  so.window_s = window_s;
  const EquationErrorResult ee =
      EquationErrorEstimate({log}, {SmoothLog(log, so)}, {log.size()}, {}, false);
  std::array<double, 6> e;
  for (int i = 0; i < 6; ++i) e[i] = std::abs(ee.theta[i] / truth[i] - 1.0);
  return e;
}

TEST(EquationErrorStartWindow, CleanLogIsExactToTheTrapezoid) {
  // Filtered with the derivative's own kernel, the linear part of (13.1)
  // holds exactly for τ held over each interval; what is left is the
  // trapezoid rule for the damping terms, relative error ≈ (Ts/T)²/12 for
  // a mode of time constant T: the fastest here is sway's 0.56 s, 2.7e-3
  // at 10 Hz. Bound: 1 % (the quadratic terms' zero columns and the
  // Coriolis products add a little). The fixed 3 s window, which compares
  // the unfiltered τ with a smoothed ν̇, is off by 28 % (Nr) here.
  const std::array<double, 6> e = StartErrors(0.0, std::nullopt);
  for (int i = 0; i < 6; ++i) EXPECT_LT(e[i], 0.01) << HullParams::kNames[i];
  const std::array<double, 6> old = StartErrors(0.0, 3.0);
  EXPECT_GT(*std::max_element(old.begin(), old.end()), 0.1);
}

TEST(EquationErrorStartWindow, NoisyLogSurgeAndYawWithinTheNoiseBound) {
  // The full sensor noise at 10 Hz. The excited DOFs (τ_x, τ_n)
  // get a window with derivative noise ≤ ρ = 5 % of the signal's variance,
  // so errors in variables bias their masses by ≤ ρ/(1 + ρ) ≈ 4.8 %;
  // allowed 3× that for the scatter of 1,200 samples and the damping's
  // coupling to the mass in its row: 15 %. (Sway, excited only through
  // m11 u r, reaches the tenth-of-the-log cap before ρ and has no such
  // bound.) The fixed 3 s window is off by 38 % (Nr) and 20 % (m11).
  const std::array<double, 6> e = StartErrors(1.0, std::nullopt);
  for (int i : {0, 2, 3, 5}) EXPECT_LT(e[i], 0.15) << HullParams::kNames[i];
  const std::array<double, 6> old = StartErrors(1.0, 3.0);
  EXPECT_GT(std::max({old[0], old[2], old[3], old[5]}), 0.15);
}

}  // namespace
}  // namespace usvtune
