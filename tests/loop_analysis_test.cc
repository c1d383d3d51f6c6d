// Loop margins (analysis/loop_analysis.h, equations.md §16) checked against
// a time-domain loop written here from the observer recursion of
// equations.md §8: the plant gain scaled by the gain margin, or a delay of
// whole samples around the delay margin, moves the loop across the
// stability boundary; the H2 noise gain is the energy of the simulated
// impulse response; and the margins obey the bounds that max |S| implies.
#include "analysis/loop_analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <numbers>
#include <vector>

#include "core/control/linear_analysis.h"

namespace usvtune {
namespace {

constexpr double kTs = 0.01;

struct Case {
  ObserverKind kind;
  ObserverForm form;
  double omega0, omegac, kappa;
};

struct Channel {
  ObserverSpec spec;
  DiscreteEso<double> eso;
  ChannelLaw law;
  double kappa;
};

Channel Make(const Case& c) {
  Channel ch;
  ch.spec.kind = c.kind;
  ch.eso = DesignDiscreteEso<double>(ch.spec, c.omega0, kTs, c.form);
  ch.law = ChannelLaw::FromBandwidth(c.omegac, 1.0, false);
  ch.kappa = c.kappa;
  return ch;
}

struct LoopRun {
  double growth;  // max |p| late over max |p| early
  double sum_u2;  // Σ U_k²
};

// The loop in the time domain: exact ZOH double integrator p̈ = κ b0 U
// with U delayed by `delay` samples, measured p (+ a unit noise sample at
// k = 1 when `impulse`), the observer in its form fed the commanded U.
LoopRun Simulate(const Channel& ch, double gain, int delay, bool impulse, int steps) {
  const int n = static_cast<int>(ch.eso.Ad.rows());
  const Eigen::RowVectorXd K = ChannelFeedbackGain(ch.spec, ch.law, n);
  const bool integral = IsIntegralVariant(ch.spec.kind);
  const double g = gain * ch.kappa * ch.law.b0;
  double p = impulse ? 0.0 : 1.0, v = 0.0, y_int = 0.0, p_prev = 0.0, u_prev = 0.0;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  std::deque<double> pipe(delay, 0.0);
  double early = 0, late = 0, sum_u2 = 0;
  for (int k = 0; k < steps; ++k) {
    // The noise sample comes at k = 1, once the trapezoid runs: at k = 0
    // y_I starts at 0 and would count it half.
    const double meas = p + (impulse && k == 1 ? 1.0 : 0.0);
    if (integral) y_int += k == 0 ? 0.0 : 0.5 * kTs * (p_prev + meas);
    p_prev = meas;
    const double y = integral ? y_int : meas;
    double u;
    if (ch.eso.form == ObserverForm::kCurrent) {
      if (k > 0) z = ch.eso.Ad * z + ch.eso.Bd * u_prev;
      z += ch.eso.L * (y - z[0]);
      u = -(K * z)(0);
    } else {
      u = -(K * z)(0);
      z = ch.eso.Ad * z + ch.eso.Bd * u + ch.eso.L * (y - z[0]);
    }
    u_prev = u;
    sum_u2 += u * u;
    pipe.push_back(u);
    const double applied = pipe.front();
    pipe.pop_front();
    p += kTs * v + 0.5 * kTs * kTs * g * applied;
    v += kTs * g * applied;
    if (k < steps / 8) early = std::max(early, std::abs(p));
    if (k >= steps - steps / 8) late = std::max(late, std::abs(p));
  }
  return {late / std::max(early, 1e-300), sum_u2};
}

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {ObserverKind::kLeso, ObserverForm::kCurrent, 10, 2, 1 / 1.2},
      {ObserverKind::kLeso, ObserverForm::kPredictive, 20, 2, 1.0},
      {ObserverKind::kGeso, ObserverForm::kCurrent, 10, 2, 1 / 1.2},
      {ObserverKind::kHeso, ObserverForm::kCurrent, 10, 2, 1 / 1.2},
      {ObserverKind::kNleso, ObserverForm::kCurrent, 10, 2, 1 / 1.2},
      {ObserverKind::kNheso, ObserverForm::kPredictive, 15, 3, 1.0},
  };
  return cases;
}

TEST(LoopAnalysis, GainMarginIsWhereTheScaledLoopLosesStability) {
  int checked = 0;
  for (const Case& c : Cases()) {
    const Channel ch = Make(c);
    const LoopMargins m = AnalyzeChannelLoop(ch.eso, ch.spec, ch.law, ch.kappa, kTs);
    ASSERT_TRUE(m.closed_loop_stable) << ObserverName(c.kind);
    ASSERT_TRUE(std::isfinite(m.gain_margin_db)) << ObserverName(c.kind);
    const double k = std::pow(10.0, m.gain_margin_db / 20);
    // ±3 % around the margin: the closed-loop eigenvalues and the
    // time-domain loop both change side.
    for (const double f : {0.97, 1.03}) {
      const double rho =
          SpectralRadius(ChannelClosedLoop(ch.eso, ch.spec, ch.law, ch.kappa * k * f, kTs));
      EXPECT_EQ(rho < 1, f < 1) << ObserverName(c.kind) << " f " << f << " rho " << rho;
      const LoopRun r = Simulate(ch, k * f, 0, false, 40000);
      EXPECT_EQ(r.growth < 1, f < 1)
          << ObserverName(c.kind) << " f " << f << " growth " << r.growth;
    }
    if (std::isfinite(m.gain_reduction_margin_db)) {
      const double kl = std::pow(10.0, m.gain_reduction_margin_db / 20);
      for (const double f : {0.97, 1.03}) {
        const double rho =
            SpectralRadius(ChannelClosedLoop(ch.eso, ch.spec, ch.law, ch.kappa * kl * f, kTs));
        EXPECT_EQ(rho<1, f> 1) << ObserverName(c.kind) << " lower, f " << f << " rho " << rho;
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(Cases().size()));
}

TEST(LoopAnalysis, DelayMarginLiesBetweenTheLastStableAndFirstUnstableWholeSampleDelay) {
  for (const Case& c : Cases()) {
    const Channel ch = Make(c);
    const LoopMargins m = AnalyzeChannelLoop(ch.eso, ch.spec, ch.law, ch.kappa, kTs);
    ASSERT_GT(m.delay_margin_s, 0) << ObserverName(c.kind);
    const double samples = m.delay_margin_s / kTs;
    std::printf(
        "%s: GM %.2f dB (lower %.2f), PM %.1f deg at %.2f rad/s, DM %.2f samples, Ms %.2f\n",
        ObserverName(c.kind), m.gain_margin_db, m.gain_reduction_margin_db, m.phase_margin_deg,
        m.gain_crossover_rad_s, samples, m.ms);
    const int below = static_cast<int>(std::floor(samples)), above = below + 1;
    EXPECT_LT(Simulate(ch, 1.0, below, false, 40000).growth, 1) << ObserverName(c.kind);
    EXPECT_GT(Simulate(ch, 1.0, above, false, 40000).growth, 1) << ObserverName(c.kind);
  }
}

TEST(LoopAnalysis, NoiseH2IsTheEnergyOfTheImpulseResponse) {
  for (const Case& c : Cases()) {
    const Channel ch = Make(c);
    const LoopMargins m = AnalyzeChannelLoop(ch.eso, ch.spec, ch.law, ch.kappa, kTs);
    const double h2 = std::sqrt(Simulate(ch, 1.0, 0, true, 200000).sum_u2);
    EXPECT_NEAR(m.noise_h2, h2, 1e-6 * h2) << ObserverName(c.kind);
    // Σ h² = (1/π) ∫₀^π |T|² dθ ≤ max |T|².
    EXPECT_GE(m.noise_hinf * (1 + 1e-9), m.noise_h2) << ObserverName(c.kind);
  }
}

// |1 + L| ≥ 1/Ms at every frequency bounds both margins from below.
TEST(LoopAnalysis, MarginsRespectTheSensitivityPeakBounds) {
  for (const Case& c : Cases()) {
    const Channel ch = Make(c);
    const LoopMargins m = AnalyzeChannelLoop(ch.eso, ch.spec, ch.law, ch.kappa, kTs);
    ASSERT_GT(m.ms, 1.0);
    EXPECT_GE(std::pow(10.0, m.gain_margin_db / 20), m.ms / (m.ms - 1) * (1 - 1e-6));
    EXPECT_GE(m.phase_margin_deg, 2 * std::asin(1 / (2 * m.ms)) * 180 / std::numbers::pi - 1e-6);
    EXPECT_LE(std::abs(m.mt - m.ms), 1.0 + 1e-9);  // |T| = |1 − S|
  }
}

// A loop with several gain crossovers: NHESO at the gains `usvtune tune
// --config configs/tune_robust.json` gives it (ω0 6.75, ωc 2.13, ωd 4.44).
// One crossover has L near +1 (180° + ∠L = −163° wrapped), far from −1;
// another carries the small margin. The phase margin is the crossover
// nearest −1, so |PM| is the smallest |180° + ∠L| over all crossovers of a
// dense scan, and it obeys the |1 + L| ≥ 1/Ms bound (a signed minimum
// reported −163° against Ms 2.16's bound of 26.8°).
TEST(LoopAnalysis, PhaseMarginIsTheGainCrossoverNearestMinusOne) {
  Channel ch;
  ch.spec.kind = ObserverKind::kNheso;
  ch.spec.omegad = {4.440403544925835};
  ch.eso = DesignDiscreteEso<double>(ch.spec, 6.748522907934843, kTs, ObserverForm::kCurrent);
  ch.law = ChannelLaw::FromBandwidth(2.1278989211452077, 1.0, false);
  ch.kappa = 1.0;
  const LoopMargins m = AnalyzeChannelLoop(ch.eso, ch.spec, ch.law, ch.kappa, kTs);
  ASSERT_TRUE(m.closed_loop_stable);
  const auto L = [&](double w) {
    return ChannelLoopGain(ch.eso, ch.spec, ch.law, ch.kappa, kTs, w);
  };
  const double w_hi = std::numbers::pi / kTs * (1 - 1e-9), w_lo = 1e-4 * w_hi;
  const int n = 200000;
  double nearest = 1e300, farthest = 0;
  int crossovers = 0;
  double w_prev = w_lo, mag_prev = std::abs(L(w_lo));
  for (int i = 1; i < n; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, double(i) / (n - 1));
    const double mag = std::abs(L(w));
    if ((mag < 1) != (mag_prev < 1)) {
      ++crossovers;
      // Neighbours are 4.6e-5 apart in ln ω: the phase moves by far less
      // than the 0.05° tolerance below between them.
      const double at = std::abs(mag - 1) < std::abs(mag_prev - 1) ? w : w_prev;
      const double pm = std::abs(std::arg(-L(at))) * 180 / std::numbers::pi;
      nearest = std::min(nearest, pm);
      farthest = std::max(farthest, pm);
    }
    w_prev = w;
    mag_prev = mag;
  }
  ASSERT_GE(crossovers, 2);
  ASSERT_GT(farthest, 90.0);  // the case exercises the choice
  EXPECT_NEAR(std::abs(m.phase_margin_deg), nearest, 0.05);
  EXPECT_GE(m.phase_margin_deg, 2 * std::asin(1 / (2 * m.ms)) * 180 / std::numbers::pi - 1e-6);
  // A positive PM at ω_gc delays the loop to marginal stability by PM/ω_gc
  // at the latest, so DM can be no longer.
  EXPECT_LE(m.delay_margin_s,
            m.phase_margin_deg * std::numbers::pi / 180 / m.gain_crossover_rad_s * (1 + 1e-12));
}

}  // namespace
}  // namespace usvtune
