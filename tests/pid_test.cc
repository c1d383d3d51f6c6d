// The PID recursion of equations.md §15, (15.1)–(15.4), against a few steps
// computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/control/pid_law.h"

namespace usvtune {
namespace {

// A few additions of O(1) terms: exact to a few ulps.
constexpr double kTol = 1e-14;

// Kp = 2, Ki = 3, Kd = 0.5, ωf = 10, Tt = 0.5 at Ts = 0.1: a = 1/(1 + 1) = 1/2,
// Kd (1 − a)/Ts = 2.5, Ts/Tt = 0.2.
PidGains HandGains() { return {2.0, 3.0, 0.5, 10.0, 0.5}; }

TEST(ChannelPid, RecursionMatchesHandComputedSteps) {
  ChannelPid pid(HandGains(), 0.1, /*feedforward=*/true);
  EXPECT_DOUBLE_EQ(pid.filter_pole(), 0.5);
  // k = 0: e_0 = 1, D_0 = 0 (e_−1 = e_0), U_0 = r̈ + Kp e = 0.5 + 2 = 2.5.
  EXPECT_NEAR(pid.VirtualInput(1.0, 0.5, 0.0), 2.5, kTol);
  EXPECT_NEAR(pid.derivative(), 0.0, kTol);
  EXPECT_NEAR(pid.velocity(), 0.0, kTol);
  // Saturated to 2: I_1 = 0 + 3 · 0.1 · 1 + 0.2 (2 − 2.5) = 0.2.
  pid.Update(2.0);
  EXPECT_NEAR(pid.integral(), 0.2, kTol);
  // k = 1: e_1 = 0.8, D_1 = 0 + 2.5 (0.8 − 1) = −0.5, U_1 = 1.6 + 0.2 − 0.5.
  EXPECT_NEAR(pid.VirtualInput(1.0, 0.0, 0.2), 1.3, kTol);
  EXPECT_NEAR(pid.derivative(), -0.5, kTol);
  EXPECT_NEAR(pid.velocity(), 0.5 * 0.2 / 0.1, kTol);  // v_1 = (1 − a)(y_1 − y_0)/Ts
  // Unsaturated: I_2 = 0.2 + 0.3 · 0.8 = 0.44.
  pid.Update(1.3);
  EXPECT_NEAR(pid.integral(), 0.44, kTol);
  // k = 2: e_2 = 1, D_2 = 0.5 (−0.5) + 2.5 (1 − 0.8) = 0.25, U_2 = 2 + 0.44 + 0.25.
  EXPECT_NEAR(pid.VirtualInput(1.5, 0.0, 0.5), 2.69, kTol);
  EXPECT_NEAR(pid.derivative(), 0.25, kTol);
  EXPECT_NEAR(pid.velocity(), 0.5 * 1.0 + 0.5 * 0.3 / 0.1, kTol);
}

TEST(ChannelPid, FeedforwardOnlyAddsTheReferenceAcceleration) {
  for (double rdd : {-1.0, 0.3, 2.0}) {
    ChannelPid with(HandGains(), 0.1, true), without(HandGains(), 0.1, false);
    EXPECT_NEAR(with.VirtualInput(1.0, rdd, 0.2) - without.VirtualInput(1.0, rdd, 0.2), rdd, kTol);
    // The same applied input: the back-calculation sees U differ by r̈,
    // Ts/Tt = 0.2.
    with.Update(0.0);
    without.Update(0.0);
    EXPECT_NEAR(with.integral() - without.integral(), -0.2 * rdd, kTol);
  }
}

TEST(ChannelPid, ResetRestoresTheFirstSample) {
  ChannelPid pid(HandGains(), 0.1, false);
  const double u0 = pid.VirtualInput(1.0, 0.0, 0.0);
  pid.Update(u0);
  (void)pid.VirtualInput(2.0, 0.0, 0.7);
  pid.Update(-1.0);
  pid.Reset();
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(pid.VirtualInput(1.0, 0.0, 0.0), u0);  // no derivative kick again
  EXPECT_EQ(pid.derivative(), 0.0);
}

TEST(ChannelPid, InfiniteTrackingTimeDisablesTheBackCalculation) {
  PidGains g = HandGains();
  g.tt = std::numeric_limits<double>::infinity();
  ChannelPid pid(g, 0.1, false);
  (void)pid.VirtualInput(1.0, 0.0, 0.0);
  pid.Update(-100.0);  // far from U_0: no effect on I
  EXPECT_NEAR(pid.integral(), g.ki * 0.1 * 1.0, kTol);
}

TEST(PidGains, BandwidthPlacesTheDoubleIntegratorLoopAtATriplePole) {
  // s³ + Kd s² + Kp s + Ki = (s + ωc)³ = s³ + 3ωc s² + 3ωc² s + ωc³.
  for (double wc : {0.1, 0.7, 2.0, 10.0}) {
    const PidGains g = PidGains::FromBandwidth(wc, 50.0);
    for (double s : {-3.0, -0.5, 0.0, 1.5}) {
      const double poly = s * s * s + g.kd * s * s + g.kp * s + g.ki;
      EXPECT_NEAR(poly, std::pow(s + wc, 3), 1e-12 * (1.0 + std::pow(std::abs(s) + wc, 3)));
    }
    EXPECT_NEAR(g.tt, std::sqrt(g.kd / g.ki), 1e-15 * g.tt);
    EXPECT_EQ(g.omegaf, 50.0);
  }
  EXPECT_TRUE(std::isinf(PidGains::DefaultTrackingTime(1.0, 0.0)));
}

}  // namespace
}  // namespace usvtune
