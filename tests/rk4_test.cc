// Order of the classic RK4 step (core/model/rk4.h): the global error at a fixed
// time T is C h⁴ + O(h⁵), so halving h divides it by 16 up to an O(h)
// relative correction. Every case below keeps λh ≤ 0.2 (λ the fastest rate),
// where that correction is a few percent: the ratio is asserted in [14, 18].
#include "core/model/rk4.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/model/disturbance.h"
#include "core/model/vessel_model.h"
#include "core/sim/plant_stepper.h"
#include "core/sim/scenario.h"

namespace usvtune {
namespace {

constexpr double kRatioLo = 14.0;  // 16 (1 ∓ 12 %): O(λh) correction with λh ≤ 0.2
constexpr double kRatioHi = 18.0;

template <typename State, typename F>
State Integrate(const F& f, const State& x0, double T, double h) {
  State x = x0;
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) x = Rk4Step(f, k * h, x, h);
  return x;
}

void ExpectFourthOrder(const char* what, double e1, double e2, double e3) {
  std::printf("%s: errors %.3e %.3e %.3e, ratios %.3f %.3f\n", what, e1, e2, e3, e1 / e2, e2 / e3);
  EXPECT_GT(e1 / e2, kRatioLo) << what << ": " << e1 << " / " << e2;
  EXPECT_LT(e1 / e2, kRatioHi) << what << ": " << e1 << " / " << e2;
  EXPECT_GT(e2 / e3, kRatioLo) << what << ": " << e2 << " / " << e3;
  EXPECT_LT(e2 / e3, kRatioHi) << what << ": " << e2 << " / " << e3;
}

TEST(Rk4, ScalarExponential) {
  // ẋ = λx, x(T) = e^{λT}. Per step RK4 gives the degree-4 Taylor polynomial
  // of e^{λh}, so the global error is ≈ T |λ|⁵ h⁴ / 120 · e^{λT}.
  const double lambda = -1.3, T = 2.0;
  auto f = [&](double, double x) { return lambda * x; };
  auto err = [&](double h) { return std::abs(Integrate(f, 1.0, T, h) - std::exp(lambda * T)); };
  const double e1 = err(0.1), e2 = err(0.05), e3 = err(0.025);
  // The leading term, predicted: within 15 % at h = 0.1 (|λ|h = 0.13).
  const double predicted = T * std::pow(std::abs(lambda), 5) * 1e-4 / 120.0 * std::exp(lambda * T);
  EXPECT_NEAR(e1, predicted, 0.15 * predicted);
  ExpectFourthOrder("exp", e1, e2, e3);
}

TEST(Rk4, TimeDependentRightHandSide) {
  // ẋ = cos(t) x, x = exp(sin t): exercises the stage times t, t + h/2, t + h.
  const double T = 3.0;
  auto f = [](double t, double x) { return std::cos(t) * x; };
  auto err = [&](double h) { return std::abs(Integrate(f, 1.0, T, h) - std::exp(std::sin(T))); };
  ExpectFourthOrder("cos(t) x", err(0.05), err(0.025), err(0.0125));
}

TEST(Rk4, Rotation) {
  // ẋ = ω [−x₂, x₁]: exact solution a rotation by ωT.
  const double omega = 2.0, T = 3.0;
  using V2 = Eigen::Vector2d;
  auto f = [&](double, const V2& x) { return V2(-omega * x[1], omega * x[0]); };
  const V2 x0(1.0, 0.5);
  const V2 exact(std::cos(omega * T) * x0[0] - std::sin(omega * T) * x0[1],
                 std::sin(omega * T) * x0[0] + std::cos(omega * T) * x0[1]);
  auto err = [&](double h) { return (Integrate(f, x0, T, h) - exact).norm(); };
  ExpectFourthOrder("rotation", err(0.04), err(0.02), err(0.01));
}

TEST(Rk4, VesselPureSurgeExponential) {
  // Pure surge with Xuu = 0: m11 u̇ = τx − Xu u, so with a = Xu/m11 and
  // u∞ = τx/Xu, u = u∞ + (u0 − u∞) e^{−at}, x = u∞ t + (u0 − u∞)(1 − e^{−at})/a;
  // v = r = ψ = 0 and y = 0 throughout.
  HullParams p = PaperHull();
  p.Xuu = 0.0;
  const double tau_x = 4.0, u0 = 0.3, T = 60.0;
  const double a = p.Xu / p.m11, u_inf = tau_x / p.Xu;
  const Vec3<double> tau(tau_x, 0.0, 0.0);
  auto f = [&](double, const Vec6<double>& s) { return VesselDerivative<double>(p, s, tau); };
  Vec6<double> x0 = Vec6<double>::Zero();
  x0[3] = u0;
  const double u_T = u_inf + (u0 - u_inf) * std::exp(-a * T);
  const double x_T = u_inf * T + (u0 - u_inf) * (1.0 - std::exp(-a * T)) / a;
  // a ≈ 0.033 s⁻¹, so steps up to 2 s keep ah ≤ 0.07.
  double eu[3], ex[3];
  const double hs[3] = {2.0, 1.0, 0.5};
  for (int i = 0; i < 3; ++i) {
    const Vec6<double> xT = Integrate(f, x0, T, hs[i]);
    eu[i] = std::abs(xT[3] - u_T);
    ex[i] = std::abs(xT[0] - x_T);
    EXPECT_EQ(xT[1], 0.0);
    EXPECT_EQ(xT[4], 0.0);
    EXPECT_EQ(xT[5], 0.0);
  }
  ExpectFourthOrder("surge u", eu[0], eu[1], eu[2]);
  ExpectFourthOrder("surge x", ex[0], ex[1], ex[2]);
}

TEST(Rk4, FullVesselAgainstFineReference) {
  // The coupled 6-state model with a constant input, against RK4 at h/64 of
  // the finest step (its own error is 64⁴ ≈ 1.7e7 times smaller).
  // The |·|· damping has no second derivative at 0, which would spoil the
  // order; the chosen input keeps u > 0, v > 0, r < 0 (checked below).
  const HullParams p = PaperHull();
  const Vec3<double> tau(3.0, 2.0, -3.0);
  auto f = [&](double, const Vec6<double>& s) { return VesselDerivative<double>(p, s, tau); };
  Vec6<double> x0;
  x0 << 0.0, 0.0, 0.3, 0.5, 0.2, -0.4;
  const double T = 5.0;
  // Premise: no velocity component changes sign on [0, T].
  {
    Vec6<double> x = x0;
    const double h = 0.01 / 64;
    for (long k = 0; k < std::lround(T / h); ++k) {
      x = Rk4Step(f, k * h, x, h);
      ASSERT_LE(std::abs(x[5]), 1.5);
      ASSERT_GT(x[3], 0.0);
      ASSERT_GT(x[4], 0.0);
      ASSERT_LT(x[5], 0.0);
    }
  }
  const Vec6<double> ref = Integrate(f, x0, T, 0.01 / 64);
  // Fastest rate: yaw, (Nr + 2 Nrr |r|)/m33 ≤ 5.3 s⁻¹ for |r| ≤ 1.5, so
  // λh ≤ 0.21 at h = 0.04.
  auto err = [&](double h) { return (Integrate(f, x0, T, h) - ref).norm(); };
  ExpectFourthOrder("vessel", err(0.04), err(0.02), err(0.01));
}

TEST(Rk4, PlantStepperIsRk4OfTheModel) {
  // PlantStepper avoids sin/cos in the RK4 stages (phasors for the
  // sinusoids, a Taylor rotation for the stage headings, values carried
  // between steps). It must still be equations.md §9.1's RK4 on [η, ν] with τ held and
  // τ_w evaluated at every stage time and state: here against Rk4Step on
  // VesselDerivative and the plain DisturbanceSum evaluation.
  Scenario s;
  s.plant.m11 *= 1.2;
  s.plant.m22 *= 1.2;
  s.plant.m33 *= 1.2;
  SinusoidDisturbance sine;
  sine.amplitude = {3.0, 3.0, 1.0};
  sine.omega = {1.0, 1.0, 1.0};
  sine.phase = {0.0, -1.0471975511965976, 0.0};
  SinusoidDisturbance fast;
  fast.amplitude = {0.5, 0.0, 0.2};
  fast.omega = {7.0, 1.0, 3.0};
  WaveOptions waves;
  waves.direction_rad = 0.4;
  WindOptions wind;
  wind.speed_m_s = 4.0;
  wind.direction_rad = 2.5;
  PolynomialDisturbance poly;
  poly.d1 = {0.01, -0.02, 0.0};
  s.disturbances = {sine, fast, BiasDisturbance{{0.0, 0.0, 3.0}}, waves, wind, poly};
  s.sim.Ts = 0.01;
  s.sim.T = 20.0;
  for (int substeps : {1, 3}) {
    s.sim.substeps = substeps;
    const DisturbanceSum disturbance(s.disturbances);
    const double h = s.sim.Ts / substeps;
    auto reference_step = [&](double t, const Vec6<double>& x, const Vec3<double>& tau) {
      auto f = [&](double ts, const Vec6<double>& xs) {
        const Vec3<double> tau_w = disturbance.Evaluate(ts, xs[2], xs.tail<3>());
        return VesselDerivative<double>(s.plant, xs, Vec3<double>(tau + tau_w));
      };
      Vec6<double> out = x;
      for (int i = 0; i < substeps; ++i) out = Rk4Step(f, t + i * h, out, h);
      return out;
    };
    PlantStepper stepper(s.plant, disturbance, s.sim.Ts, substeps);
    Vec6<double> x;
    x << 0.0, 10.0, 0.1, 0.5, 0.0, 0.0;
    Vec6<double> x_ref = x;
    double worst_step = 0.0;
    for (long k = 0; k < 2000; ++k) {
      const double t = k * s.sim.Ts;
      // A varying force that turns the vessel (|r| up to ≈ 1 rad/s).
      const Vec3<double> tau(20.0 * std::sin(0.3 * t), 5.0 * std::cos(t), 1.5 * std::sin(0.7 * t));
      const Vec6<double> next = stepper.Step(t, x, tau);
      // One step from the same state: only the rounding of the shortcuts
      // (≈ 1e-15 relative per evaluation; the carry is refreshed every 32
      // steps) separates the two, times a step's Lipschitz factor ≈ 1.
      const Vec6<double> want = reference_step(t, x, tau);
      const double err = (next - want).cwiseAbs().maxCoeff() / (1.0 + want.cwiseAbs().maxCoeff());
      worst_step = std::max(worst_step, err);
      ASSERT_LT(err, 1e-13) << "substeps " << substeps << " step " << k;
      x_ref = reference_step(t, x_ref, tau);
      x = next;
    }
    // Over 20 s the two trajectories stay together (damped, not chaotic).
    EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + x_ref.cwiseAbs().maxCoeff()));
    // A fresh stepper (nothing carried) gives the same step to rounding.
    const Vec6<double> no_carry =
        PlantStepper(s.plant, disturbance, s.sim.Ts, substeps).Step(1.0, x, Vec3<double>(1, 2, 3));
    const Vec6<double> want = reference_step(1.0, x, Vec3<double>(1, 2, 3));
    EXPECT_LT((no_carry - want).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + want.cwiseAbs().maxCoeff()));
    std::printf(
        "PlantStepper vs Rk4Step, substeps %d: worst relative step difference %.2e, "
        "after 20 s %.2e\n",
        substeps, worst_step, (x - x_ref).cwiseAbs().maxCoeff());
  }
}

TEST(Rk4, PlantStepperCarriesTheHeadingAndFallsBackBeyondThePhasors) {
  // Two properties the RK4 comparison above does not reach: the heading's
  // cos/sin handed on to the input mapping are those of the heading where
  // the last step ended, and only there; and a disturbance with more
  // sinusoid groups than Phasors holds (evaluated directly, sin/cos per
  // stage) is still RK4 of the model.
  Scenario s;
  SinusoidDisturbance low, high, more;
  low.amplitude = high.amplitude = more.amplitude = {1.0, 0.5, 0.2};
  low.omega = {0.5, 1.0, 1.5};
  high.omega = {2.0, 2.5, 3.0};
  more.omega = {3.5, 4.0, 4.5};
  s.disturbances = {low, high, more};  // nine groups
  const DisturbanceSum disturbance(s.disturbances);
  ASSERT_FALSE(disturbance.phasable());
  const double Ts = 0.05;
  PlantStepper stepper(s.plant, disturbance, Ts, 1);
  Vec6<double> x;
  x << 1.0, 2.0, 0.3, 0.4, 0.1, 0.2;
  const Vec3<double> tau(5.0, 1.0, 2.0);
  double c = 2.0, sn = 2.0;
  EXPECT_FALSE(stepper.CarriedHeading(0.0, x[2], &c, &sn)) << "nothing carried yet";
  EXPECT_EQ(c, 2.0);  // untouched
  auto f = [&](double ts, const Vec6<double>& xs) {
    const Vec3<double> tau_w = disturbance.Evaluate(ts, xs[2], xs.tail<3>());
    return VesselDerivative<double>(s.plant, xs, Vec3<double>(tau + tau_w));
  };
  int carried = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = k * Ts;
    const Vec6<double> next = stepper.Step(t, x, tau);
    const Vec6<double> want = Rk4Step(f, t, x, Ts);
    ASSERT_LT((next - want).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + want.cwiseAbs().maxCoeff()))
        << "step " << k;
    x = next;
    // The carried values drift by a rounding or two per step until they are
    // refreshed (equations.md §9.1): within 1e-14 of the exact ones. They
    // are withheld only when due for the exact refresh, every 32 steps.
    const double t_next = (k + 1) * Ts;
    if (stepper.CarriedHeading(t_next, x[2], &c, &sn)) {
      ++carried;
      EXPECT_NEAR(c, std::cos(x[2]), 1e-14) << "step " << k;
      EXPECT_NEAR(sn, std::sin(x[2]), 1e-14) << "step " << k;
    }
    EXPECT_FALSE(stepper.CarriedHeading(t_next + Ts, x[2], &c, &sn)) << "another time";
    EXPECT_FALSE(stepper.CarriedHeading(t_next, x[2] + 1e-3, &c, &sn)) << "another heading";
  }
  EXPECT_GE(carried, 100 - 100 / 32);
}

}  // namespace
}  // namespace usvtune
