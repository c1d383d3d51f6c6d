// Loop margins of the PID baseline (analysis/loop_analysis.h,
// equations.md §15, §16.5) checked against a time-domain loop that runs
// the PID's own recursion (ChannelPid, core/control/pid_law.h) on an exact
// ZOH double integrator: the plant gain scaled by the gain margins, or a
// delay of whole samples around the delay margin, moves the loop across
// the stability boundary; the H2 noise gain is the energy of the simulated
// impulse response; C(z) is the transfer function of (15.1)–(15.3); and
// the margins obey the bounds max |S| implies.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <deque>
#include <numbers>
#include <vector>

#include "analysis/loop_analysis.h"
#include "core/control/linear_analysis.h"
#include "core/control/pid_law.h"

namespace usvtune {
namespace {

constexpr double kTs = 0.01;

struct Case {
  double omegac, omegaf, kappa;
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {{2.0, 100.0, 1 / 1.2},
                                          {2.0, 50.0, 1.0},
                                          {1.0, 20.0, 1.3},
                                          {5.0, 500.0, 1 / 1.2},
                                          {0.5, 10.0, 1.0}};
  return cases;
}

struct LoopRun {
  double growth;  // max |p| late over max |p| early
  double sum_u2;  // Σ U_k²
};

// The loop at r = 0: ChannelPid on y = p (+ a unit noise sample at k = 1
// when `impulse`), U delayed by `delay` samples into p̈ = gain κ U, exact
// ZOH. U_applied = U: no limit, so the back-calculation term is zero.
LoopRun Simulate(const Case& c, double gain, int delay, bool impulse, int steps) {
  ChannelPid pid(PidGains::FromBandwidth(c.omegac, c.omegaf), kTs, false);
  const double g = gain * c.kappa;
  double p = impulse ? 0.0 : 1.0, v = 0.0;
  std::deque<double> pipe(delay, 0.0);
  double early = 0, late = 0, sum_u2 = 0;
  for (int k = 0; k < steps; ++k) {
    // The impulse at k = 1: the first sample sets e_−1 = e_0 (D_0 = 0),
    // which a noise sample at k = 0 would bypass.
    const double y = p + (impulse && k == 1 ? 1.0 : 0.0);
    const double u = pid.VirtualInput(0.0, 0.0, y);
    pid.Update(u);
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

LoopMargins Margins(const Case& c) {
  return AnalyzePidChannelLoop(PidGains::FromBandwidth(c.omegac, c.omegaf), c.kappa, kTs);
}

double Rho(const Case& c, double gain) {
  return SpectralRadius(
      ChannelPidClosedLoop(PidGains::FromBandwidth(c.omegac, c.omegaf), c.kappa * gain, kTs));
}

// L = C P with C(z) = Kp + Ki Ts/(z − 1) + c (z − 1)/(z − a): I of (15.3)
// sums Ki Ts e one period late, D of (15.1) is c (1 − z⁻¹)/(1 − a z⁻¹).
TEST(PidLoopAnalysis, LoopGainIsTheTransferFunctionOfTheRecursion) {
  for (const Case& c : Cases()) {
    const PidGains g = PidGains::FromBandwidth(c.omegac, c.omegaf);
    const double a = 1.0 / (1.0 + g.omegaf * kTs), cd = g.kd * (1.0 - a) / kTs;
    for (double w : {0.01, 0.3, 2.0, 30.0, 300.0}) {
      const std::complex<double> z = std::polar(1.0, w * kTs);
      const std::complex<double> C = g.kp + g.ki * kTs / (z - 1.0) + cd * (z - 1.0) / (z - a);
      const std::complex<double> P =
          c.kappa * kTs * kTs * (z + 1.0) / (2.0 * (z - 1.0) * (z - 1.0));
      const std::complex<double> L = PidChannelLoopGain(g, c.kappa, kTs, w);
      // Both sides are a few rational operations on the same numbers:
      // they agree to roundoff of |L| (a 1e-9 share covers |z − 1| ~ 1e-4).
      EXPECT_LE(std::abs(L - C * P), 1e-9 * std::abs(C * P)) << "w " << w;
    }
  }
}

TEST(PidLoopAnalysis, GainMarginsAreWhereTheScaledLoopLosesStability) {
  int upper = 0, lower = 0;
  for (const Case& c : Cases()) {
    const LoopMargins m = Margins(c);
    ASSERT_TRUE(m.closed_loop_stable) << c.omegac << " " << c.omegaf;
    // ±3 % around each margin the eigenvalues and the PID's own loop
    // both change side.
    if (std::isfinite(m.gain_margin_db)) {
      const double k = std::pow(10.0, m.gain_margin_db / 20);
      for (const double f : {0.97, 1.03}) {
        EXPECT_EQ(Rho(c, k * f) < 1, f < 1) << c.omegac << " f " << f;
        EXPECT_EQ(Simulate(c, k * f, 0, false, 60000).growth < 1, f < 1) << c.omegac << " f " << f;
      }
      ++upper;
    }
    // A double integrator under PI action is conditionally stable: too
    // little gain loses it too.
    if (std::isfinite(m.gain_reduction_margin_db)) {
      const double k = std::pow(10.0, m.gain_reduction_margin_db / 20);
      for (const double f : {0.97, 1.03}) EXPECT_EQ(Rho(c, k * f) < 1, f > 1) << c.omegac;
      ++lower;
    }
  }
  EXPECT_GT(upper, 0);
  EXPECT_GT(lower, 0);
}

// The closed loop with U delayed by d whole samples, brute force: the
// state [p, v, I, q, U_k−1 … U_k−d] of the PID's realisation (linear_analysis.h)
// with a shift register; its spectral radius, from the eigenvalues.
double DelayedRho(const Case& c, int d) {
  const PidGains g = PidGains::FromBandwidth(c.omegac, c.omegaf);
  const double a = 1.0 / (1.0 + g.omegaf * kTs), cd = g.kd * (1.0 - a) / kTs;
  const int n = 4 + d;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  const Eigen::RowVector4d G(-(g.kp + cd), 0.0, 1.0, 1.0);  // U_k = G [p, v, I, q]
  M(0, 0) = 1.0;
  M(0, 1) = kTs;
  M(1, 1) = 1.0;
  M(2, 0) = -g.ki * kTs;
  M(2, 2) = 1.0;
  M(3, 0) = (1.0 - a) * cd;
  M(3, 3) = a;
  if (d == 0) {
    M.block(0, 0, 1, 4) += 0.5 * kTs * kTs * c.kappa * G;
    M.block(1, 0, 1, 4) += kTs * c.kappa * G;
  } else {
    M(0, 3 + d) = 0.5 * kTs * kTs * c.kappa;  // the oldest U is applied
    M(1, 3 + d) = kTs * c.kappa;
    M.block(4, 0, 1, 4) = G;  // the newest U enters the register
    for (int k = 1; k < d; ++k) M(4 + k, 3 + k) = 1.0;
  }
  return M.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(PidLoopAnalysis, DelayMarginLiesBetweenTheLastStableAndFirstUnstableWholeSampleDelay) {
  for (const Case& c : Cases()) {
    const LoopMargins m = Margins(c);
    ASSERT_GT(m.delay_margin_s, 0) << c.omegac;
    const double samples = m.delay_margin_s / kTs;
    std::printf(
        "PID wc %.2g wf %.3g k %.3g: GM %.2f dB (lower %.2f), PM %.1f deg at %.2f rad/s, "
        "DM %.2f samples, Ms %.2f\n",
        c.omegac, c.omegaf, c.kappa, m.gain_margin_db, m.gain_reduction_margin_db,
        m.phase_margin_deg, m.gain_crossover_rad_s, samples, m.ms);
    // ⌊DM/Ts⌋ samples of delay leave the closed loop stable, one more
    // does not: the eigenvalues see any excess, however small.
    const int below = static_cast<int>(std::floor(samples)), above = below + 1;
    EXPECT_LT(DelayedRho(c, below), 1.0) << c.omegac;
    EXPECT_GT(DelayedRho(c, above), 1.0) << c.omegac;
    // The PID's own recursion agrees where the margin is not within 0.1
    // sample of a whole one: closer, the slowest mode's modulus is so near
    // 1 that the run would have to be far longer to show the growth.
    const double frac = samples - below;
    if (frac < 0.1 || frac > 0.9) continue;
    const int steps = static_cast<int>(std::max(60000.0, 400.0 / (c.omegac * kTs)));
    EXPECT_LT(Simulate(c, 1.0, below, false, steps).growth, 1) << c.omegac;
    EXPECT_GT(Simulate(c, 1.0, above, false, steps).growth, 1) << c.omegac;
  }
}

TEST(PidLoopAnalysis, NoiseH2IsTheEnergyOfTheImpulseResponse) {
  for (const Case& c : Cases()) {
    const LoopMargins m = Margins(c);
    // The slowest closed-loop mode decays like ρ^k; after 1e6 samples the
    // tail of Σ U² is far below the 1e-6 relative tolerance for these ρ.
    const double h2 = std::sqrt(Simulate(c, 1.0, 0, true, 1000000).sum_u2);
    EXPECT_NEAR(m.noise_h2, h2, 1e-6 * h2) << c.omegac;
    EXPECT_GE(m.noise_hinf * (1 + 1e-9), m.noise_h2) << c.omegac;  // Σ h² ≤ max |T|²
  }
}

// |1 + L| ≥ 1/Ms at every frequency bounds both margins from below.
TEST(PidLoopAnalysis, MarginsRespectTheSensitivityPeakBounds) {
  for (const Case& c : Cases()) {
    const LoopMargins m = Margins(c);
    ASSERT_GT(m.ms, 1.0);
    if (std::isfinite(m.gain_margin_db)) {
      EXPECT_GE(std::pow(10.0, m.gain_margin_db / 20), m.ms / (m.ms - 1) * (1 - 1e-6));
    }
    EXPECT_GE(m.phase_margin_deg, 2 * std::asin(1 / (2 * m.ms)) * 180 / std::numbers::pi - 1e-6);
    EXPECT_LE(std::abs(m.mt - m.ms), 1.0 + 1e-9);  // |T| = |1 − S|
  }
}

}  // namespace
}  // namespace usvtune
