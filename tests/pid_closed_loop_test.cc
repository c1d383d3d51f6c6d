// The PID baseline in closed loop (equations.md §15).
//
// On one channel ÿ = κ U + d, sampled exactly with U held (ZOH), the PID's
// loop C(s)/s² is type 3 without feedforward: the error transfer is
// s³/(s + ωc)³ for ωf → ∞, so a step and a ramp leave no steady error, and a
// constant d is removed by the integral. With r = 1 and the plant at rest,
// e(t) = e^{−ωc t}(1 + ωc t − ωc² t²) (solve (s + ωc)³ with e(0) = 1,
// ė(0) = 0, ë(0) = −Kp). The filter and the sampling move the triple pole:
// ÿ = U with (15.1) has s⁴/ωf + s³ + (Kd + Kp/ωf)s² + (Kp + Ki/ωf)s + Ki,
// which is (s + ωc)³ + δ(s) with δ(−ωc) = 3ωc⁴/ωf, so the triple pole splits
// by ωc (3ωc/ωf)^{1/3}; the sample-and-hold adds Ts/2 of delay, ε = ωc Ts/2
// the same way. The bounds below use the decay rate σ the linear analysis
// (ChannelPidClosedLoop) gives, and check σ against those splittings.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <vector>

#include "core/control/linear_analysis.h"
#include "core/control/pid_law.h"
#include "core/sim/cost.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct ChannelRun {
  std::vector<double> t, e, u, i, d;  // error, applied U, I_k+1, D_k
  double max_abs_e_after(double t0) const {
    double m = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0) m = std::max(m, std::abs(e[k]));
    return m;
  }
};

struct Plant {
  double kappa = 1.0, d = 0.0, umax = kInf;
};

// r(t) and r̈(t); the PID without feedforward unless `ff`.
ChannelRun Simulate(const PidGains& g, double Ts, double T, const Plant& plant,
                    const std::function<double(double)>& r, bool ff = false) {
  ChannelPid pid(g, Ts, ff);
  ChannelRun out;
  double p = 0.0, v = 0.0;
  const long K = std::lround(T / Ts);
  for (long k = 0; k <= K; ++k) {
    const double t = k * Ts;
    const double u = pid.VirtualInput(r(t), 0.0, p);
    const double ua = std::clamp(u, -plant.umax, plant.umax);
    out.t.push_back(t);
    out.e.push_back(r(t) - p);
    out.u.push_back(ua);
    out.d.push_back(pid.derivative());
    const double acc = plant.kappa * ua + plant.d;  // exact ZOH of ÿ = acc
    p += Ts * v + 0.5 * Ts * Ts * acc;
    v += Ts * acc;
    pid.Update(ua);
    out.i.push_back(pid.integral());
  }
  return out;
}

// σ = −ln ρ / Ts, the decay rate of the slowest mode of the discrete loop.
double DecayRate(const PidGains& g, double kappa, double Ts) {
  return -std::log(SpectralRadius(ChannelPidClosedLoop(g, kappa, Ts))) / Ts;
}

// How far the filter and the hold may move the triple pole (file comment).
double PoleSplit(double wc, double wf, double Ts) {
  return wc * (std::cbrt(3.0 * wc / wf) + std::cbrt(0.5 * wc * Ts));
}

TEST(PidClosedLoop, StepErrorFollowsTheTriplePoleEnvelope) {
  const double wc = 1.0, wf = 100.0, Ts = 0.01;
  const PidGains g = PidGains::FromBandwidth(wc, wf);
  const double sigma = DecayRate(g, 1.0, Ts);
  ASSERT_GT(sigma, 0.0);
  EXPECT_NEAR(sigma, wc, PoleSplit(wc, wf, Ts));
  const ChannelRun run = Simulate(g, Ts, 40.0, {}, [](double) { return 1.0; });
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    const double wt = wc * run.t[k];
    // The continuous envelope, decaying at σ instead of ωc, with the
    // polynomial's coefficients allowed the relative split (ωc − σ)/ωc + 10 %.
    const double slack = 1.1 + std::abs(wc - sigma) / wc;
    const double bound = slack * (1.0 + wt + wt * wt) * std::exp(-sigma * run.t[k]);
    ASSERT_LE(std::abs(run.e[k]), bound) << "t = " << run.t[k];
  }
  // And close to the continuous e(t) early on, where the split has not yet
  // accumulated: |Δe| ≲ (split) t e^{−σt} (1 + ωc t)².
  for (std::size_t k = 0; k < run.t.size() && run.t[k] <= 1.0; ++k) {
    const double t = run.t[k], wt = wc * t;
    const double exact = std::exp(-wc * t) * (1.0 + wt - wt * wt);
    EXPECT_NEAR(run.e[k], exact, 2.0 * PoleSplit(wc, wf, Ts) * t * (1 + wt) * (1 + wt) + 1e-12)
        << "t = " << t;
  }
  EXPECT_LT(run.max_abs_e_after(35.0), 40.0 * 40.0 * std::exp(-sigma * 35.0));
}

TEST(PidClosedLoop, RampErrorVanishesWithoutFeedforward) {
  // Type 3: E(s) = s/(s + ωc)³ for r = t; a PD (Ki = 0) would keep e → 0
  // too but only a type-2 loop: a ramp is still tracked, a parabola not.
  // Here the ramp's steady error must vanish at the loop's decay rate.
  const double wc = 2.0, wf = 100.0, Ts = 0.01;
  const PidGains g = PidGains::FromBandwidth(wc, wf);
  const double sigma = DecayRate(g, 1.0, Ts);
  const ChannelRun run = Simulate(g, Ts, 30.0, {}, [](double t) { return 0.5 * t; });
  // The first sample's error is 0; the ramp's e peaks at O(0.5/ωc) and then
  // decays like t² e^{−σt}.
  double peak = 0.0;
  for (double e : run.e) peak = std::max(peak, std::abs(e));
  EXPECT_LT(peak, 0.5 / wc);
  EXPECT_LT(run.max_abs_e_after(20.0), 0.5 / wc * 400.0 * std::exp(-sigma * 20.0));
  EXPECT_LT(run.max_abs_e_after(20.0), 1e-8);
}

TEST(PidClosedLoop, IntegralRemovesAConstantDisturbance) {
  const double wc = 1.0, wf = 100.0, Ts = 0.01, d = 0.5, kappa = 1.0 / 1.2;
  const PidGains g = PidGains::FromBandwidth(wc, wf);
  const Plant plant{kappa, d, kInf};
  const auto zero = [](double) { return 0.0; };
  const ChannelRun pid = Simulate(g, Ts, 60.0, plant, zero);
  EXPECT_LT(pid.max_abs_e_after(50.0), 1e-6);
  // Premise: without the integral the same loop keeps e = −d/(κ Kp).
  PidGains pd = g;
  pd.ki = 0.0;
  pd.tt = kInf;
  const ChannelRun no_i = Simulate(pd, Ts, 60.0, plant, zero);
  EXPECT_NEAR(no_i.e.back(), -d / (kappa * g.kp), 1e-6);
  // The integrator settles at what cancels d: I = −d/κ.
  EXPECT_NEAR(pid.i.back(), -d / kappa, 1e-6);
}

TEST(PidClosedLoop, BackCalculationLimitsOvershootAndTheIntegrator) {
  // A unit step with |U| ≤ 0.2: Kp e_0 = 3 is far above the limit.
  const double wc = 1.0, wf = 100.0, Ts = 0.01, umax = 0.2;
  const PidGains g = PidGains::FromBandwidth(wc, wf);
  PidGains no_aw = g;
  no_aw.tt = kInf;
  const auto step = [](double) { return 1.0; };
  const ChannelRun aw = Simulate(g, Ts, 80.0, {1.0, 0.0, umax}, step);
  const ChannelRun wind = Simulate(no_aw, Ts, 80.0, {1.0, 0.0, umax}, step);
  const auto overshoot = [](const ChannelRun& r) {
    return -*std::min_element(r.e.begin(), r.e.end());  // y above r = 1
  };
  const auto max_abs = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  EXPECT_LT(overshoot(aw), 0.5 * overshoot(wind));
  // Where (15.3) rests while saturated, I = U_applied + (Ki Tt − Kp) e − D:
  // with |e| ≤ 1 + overshoot and |D| from the run, |I| cannot leave
  // umax + (Ki Tt + Kp)(1 + overshoot) + max |D| (the integrator tracks that
  // point monotonically at rate 1/Tt).
  const double e_max = 1.0 + overshoot(aw);
  EXPECT_LE(max_abs(aw.i), umax + (g.ki * g.tt + g.kp) * e_max + max_abs(aw.d));
  EXPECT_LT(max_abs(aw.i), max_abs(wind.i));
  // Both settle (the limit binds only transiently).
  EXPECT_LT(aw.max_abs_e_after(70.0), 1e-3);
}

TEST(PidLinearLoop, PolesApproachTheTriplePoleAndTheFilterPole) {
  for (double wc : {0.5, 1.0, 2.0}) {
    const double wf = 1000.0, Ts = 1e-4;
    const PidGains g = PidGains::FromBandwidth(wc, wf);
    const Eigen::Vector4cd z = ChannelPidClosedLoop(g, 1.0, Ts).eigenvalues();
    // The filter pole: the one farthest from z = 1. Its continuous root is
    // −ωf plus the triple's 3ωc (the roots sum to −ωf), so z ≈ a (1 + 3ωc Ts).
    int fast = 0;
    for (int j = 1; j < 4; ++j)
      if (std::abs(1.0 - z[j]) > std::abs(1.0 - z[fast])) fast = j;
    const double a = 1.0 / (1.0 + wf * Ts);
    EXPECT_NEAR(z[fast].real(), a, 2.0 * 3.0 * wc * Ts) << "wc " << wc;
    EXPECT_NEAR(z[fast].imag(), 0.0, 1e-12);
    for (int j = 0; j < 4; ++j) {
      if (j == fast) continue;
      const std::complex<double> s = std::log(z[j]) / Ts;
      // ωc (3ωc/ωf)^{1/3} of the filter plus the hold's share, and the
      // eigensolver's (1e-16)^{1/3}/Ts on a triple root.
      EXPECT_LT(std::abs(s + wc), 1.5 * PoleSplit(wc, wf, Ts) + 5e-6 / Ts)
          << "wc " << wc << " pole " << s;
      EXPECT_NEAR(std::abs(z[j]), std::exp(-wc * Ts), 1.5 * PoleSplit(wc, wf, Ts) * Ts + 5e-6);
    }
  }
}

TEST(PidLinearLoop, MatchesTheSimulatedDecay) {
  // The matrix is the recursion: a free response of the simulated channel
  // equals M^k applied to its initial state (p = 1, v = 0, I = 0, q = −c e_0).
  const double Ts = 0.05;
  const PidGains g = PidGains::FromBandwidth(1.5, 40.0);
  const ChannelRun run = Simulate(g, Ts, 5.0, {0.8, 0.0, kInf}, [](double) { return 0.0; });
  // Start the channel at p = 1 by shifting the reference: e = r − p.
  const ChannelRun shifted = Simulate(g, Ts, 5.0, {0.8, 0.0, kInf}, [](double) { return 1.0; });
  const Eigen::Matrix4d M = ChannelPidClosedLoop(g, 0.8, Ts);
  const double a = 1.0 / (1.0 + g.omegaf * Ts), c = g.kd * (1.0 - a) / Ts;
  // In the shifted run p' = p − 1 is the loop's state with r = 0.
  Eigen::Vector4d s(-1.0, 0.0, 0.0, -c * 1.0);  // e_0 = 1: q_0 = −c e_0
  for (std::size_t k = 0; k < shifted.t.size(); ++k) {
    ASSERT_NEAR(-s[0], shifted.e[k], 1e-12) << "k " << k;
    s = M * s;
  }
  EXPECT_EQ(run.e.back(), 0.0);  // r = 0 from rest: nothing moves
}

TEST(PidLinearLoop, CostRejectsAnUnstablePidBeforeSimulating) {
  Scenario s = PaperScenario();
  s.controller.type = ControllerOptions::Type::kPid;
  s.sim.T = 20.0;
  EXPECT_LT(LinearSpectralRadius(s), 1.0);
  // Raising ωc Ts, the sampled loop loses stability (the hold's Ts/2 delay
  // eats the triple pole's phase margin); the first such ωc is rejected by
  // the cost without a run, and a run of it indeed diverges.
  double rho = 0.0, wc = 2.0;
  for (; wc < 400.0 && rho < 1.0; wc *= 1.25) {
    s.controller.pid.omegac = {wc, wc, wc};
    rho = LinearSpectralRadius(s);
  }
  ASSERT_GT(rho, 1.0);
  RecordProperty("first_unstable_omegac_Ts", std::to_string(wc / 1.25 * s.sim.Ts));
  EXPECT_GT(wc / 1.25 * s.sim.Ts, 0.1);  // far beyond any sensible design
  const CostBreakdown b = EvaluateCost(s, CostOptions{});
  EXPECT_EQ(b.status, CostStatus::kLinearUnstable) << b.message;
  EXPECT_FALSE(b.simulated);
}

// ---- the simulator's PID path on the vessel ------------------------------

Scenario PidVessel(double T) {
  Scenario s = PaperScenario();
  s.controller.type = ControllerOptions::Type::kPid;
  s.sim.T = T;
  return s;
}

TEST(PidSimulator, TracksAStepAndARampInXOnTheVessel) {
  // A line along x (ψ_d = 0, y_d = 0): the channels decouple at ψ = 0, and
  // the hull's drag at constant speed is a constant disturbance the
  // integral removes; no feedforward, so the loop is type 3 (file comment).
  for (double speed : {0.0, 0.5}) {
    Scenario s = PidVessel(60.0);
    s.disturbances.clear();
    s.controller.feedforward = false;
    s.reference.type = ReferenceOptions::Type::kLine;
    s.reference.speed = speed;
    s.sim.initial_state.setZero();
    s.sim.initial_state[0] = speed == 0.0 ? -1.0 : 0.0;  // the step: 1 m behind
    double late = 0.0, cross = 0.0;
    const RunStatus st = Simulator(s).Run([&](const StepSample& x) {
      if (x.t >= 50.0) late = std::max(late, std::abs(x.ref.r[0] - x.x[0]));
      cross = std::max(cross, std::abs(x.x[1]) + std::abs(x.x[2]));
    });
    ASSERT_TRUE(st.stable) << RunFailureName(st.failure);
    // e^{−σ 50} (ωc 50)² with σ ≈ ωc = 2 is far below this.
    EXPECT_LT(late, 1e-6) << "speed " << speed;
    EXPECT_LT(cross, 1e-12) << "speed " << speed;  // decoupled: y and ψ stay at 0
  }
}

TEST(PidSimulator, StepSampleCarriesTheMeasurementAndTheFilteredVelocity) {
  Scenario s = PidVessel(10.0);
  s.noise.std = {0.01, 0.01, 0.001};
  const double a = 1.0 / (1.0 + s.controller.pid.omegaf[0] * s.sim.Ts);
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), y_prev = Eigen::Vector3d::Zero();
  long n = 0;
  const RunStatus st = Simulator(s).Run([&](const StepSample& x) {
    if (x.k > 0) v = a * v + (1.0 - a) * (x.y - y_prev) / s.sim.Ts;
    y_prev = x.y;
    n += x.p_hat == x.y && x.f_hat == Eigen::Vector3d::Zero() &&
         (x.v_hat - v).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + v.cwiseAbs().maxCoeff());
  });
  ASSERT_TRUE(st.stable);
  EXPECT_EQ(n, st.samples);
}

TEST(PidSimulator, HonoursTheRateLimitAndTheMagnitude) {
  Scenario s = PidVessel(40.0);
  s.sim.initial_state << 0.0, 2.0, 0.1, 0.5, 0.0, 0.0;
  const Eigen::Vector3d tau_max(20.0, 20.0, 5.0), rate(40.0, 40.0, 10.0);
  s.controller.tau_max = tau_max;
  s.controller.tau_rate_max = rate;
  const Eigen::Vector3d step = rate * s.sim.Ts;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  long bound = 0;
  bool ok = true;
  const RunStatus st = Simulator(s).Run([&](const StepSample& x) {
    for (int i = 0; i < 3; ++i) {
      ok &= std::abs(x.tau_b[i] - prev[i]) <= step[i] * (1 + 1e-12);
      ok &= std::abs(x.tau_b[i]) <= tau_max[i];
      bound += std::abs(std::abs(x.tau_b[i] - prev[i]) - step[i]) < 1e-9 * step[i];
    }
    prev = x.tau_b;
  });
  ASSERT_TRUE(st.stable) << RunFailureName(st.failure);
  EXPECT_TRUE(ok);
  EXPECT_GT(bound, 5);  // premise: the rate limit bound
}

}  // namespace
}  // namespace usvtune
