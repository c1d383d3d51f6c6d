// The actuator rate limit in the closed loop (equations.md §14, (14.1)):
// τ_k steps at most ṫ_max Ts from τ_k−1 (τ_−1 = 0), then |τ_k| ≤ τ_max,
// and the observer is fed the virtual input of the applied τ_k, so that a
// limited transient leaves no lasting bias in f̂ (no windup).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

const Eigen::Vector3d kTauMax(20.0, 20.0, 5.0);
const Eigen::Vector3d kRate(40.0, 40.0, 10.0);  // full scale in 0.5 s

// The paper scenario started on the reference's first pose with a 2 m
// sway offset: the demand at start is far above what the rate allows.
Scenario Limited(ObserverKind kind, bool rate_limited) {
  Scenario s = PaperScenario(kind);
  s.sim.T = 60.0;
  s.sim.initial_state << 0.0, 2.0, 0.1, 0.5, 0.0, 0.0;
  s.controller.tau_max = kTauMax;
  if (rate_limited) s.controller.tau_rate_max = kRate;
  return s;
}

std::vector<StepSample> Record(const Scenario& s, RunStatus* status) {
  std::vector<StepSample> log;
  *status = Simulator(s).Run([&](const StepSample& x) { log.push_back(x); });
  return log;
}

TEST(RateLimit, EveryStepIsWithinTheRateAndTheMagnitude) {
  for (ObserverKind kind : {ObserverKind::kLeso, ObserverKind::kHeso, ObserverKind::kNleso}) {
    const Scenario s = Limited(kind, true);
    RunStatus st;
    const std::vector<StepSample> log = Record(s, &st);
    ASSERT_TRUE(st.stable) << ObserverName(kind) << ": " << RunFailureName(st.failure);
    const Eigen::Vector3d step = kRate * s.sim.Ts;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    long rate_bound = 0;
    for (const StepSample& x : log) {
      for (int i = 0; i < 3; ++i) {
        // One clamp in floating point: exact up to the rounding of τ_k−1 ± step.
        ASSERT_LE(std::abs(x.tau_b[i] - prev[i]), step[i] * (1 + 1e-12)) << "k " << x.k;
        ASSERT_LE(std::abs(x.tau_b[i]), kTauMax[i]);
        rate_bound += std::abs(std::abs(x.tau_b[i] - prev[i]) - step[i]) < 1e-9 * step[i];
      }
      prev = x.tau_b;
    }
    // Premise: the limit really binds (the start transient).
    EXPECT_GT(rate_bound, 5) << ObserverName(kind);
  }
}

TEST(RateLimit, TheObserverIsFedTheAppliedInput) {
  // u_applied maps forward to the applied force, M̂ J(ψ_meas)ᵀ U_applied = τ_k,
  // at every sample; the noise-free ψ_meas is ψ.
  const Scenario s = Limited(ObserverKind::kHeso, true);
  RunStatus st;
  const std::vector<StepSample> log = Record(s, &st);
  ASSERT_TRUE(st.stable);
  const Eigen::Vector3d m(s.nominal.m11, s.nominal.m22, s.nominal.m33);
  for (const StepSample& x : log) {
    const double c = std::cos(x.y[2]), sn = std::sin(x.y[2]);
    const Eigen::Vector3d u = x.u_applied;
    const Eigen::Vector3d tau(m[0] * (c * u[0] + sn * u[1]), m[1] * (-sn * u[0] + c * u[1]),
                              m[2] * u[2]);
    // A rotation and a scaling: a few roundings of |M̂||U| ≤ |τ|-sized terms.
    ASSERT_LE((tau - x.tau_b).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + x.tau_b.cwiseAbs().maxCoeff()))
        << "k " << x.k;
  }
}

TEST(RateLimit, ALimitedStartLeavesNoLastingError) {
  // Once the limit has stopped binding, the two loops are the same linear
  // time-invariant system from different states; both decay at the observer
  // and controller rates (slowest e^{−ωc t}, ωc = 2 /s), so by t ≥ 40 s the
  // start is forgotten to ≈ e^{−80} and the steady errors agree. A
  // wound-up observer would keep a bias instead.
  RunStatus st_free, st_rate;
  const std::vector<StepSample> free_log = Record(Limited(ObserverKind::kHeso, false), &st_free);
  const std::vector<StepSample> rate_log = Record(Limited(ObserverKind::kHeso, true), &st_rate);
  ASSERT_TRUE(st_free.stable && st_rate.stable);
  ASSERT_EQ(free_log.size(), rate_log.size());
  for (std::size_t k = 0; k < free_log.size(); ++k) {
    if (free_log[k].t < 40.0) continue;
    for (int i = 0; i < 3; ++i) {
      const double e_free = free_log[k].ref.r[i] - free_log[k].x[i];
      const double e_rate = rate_log[k].ref.r[i] - rate_log[k].x[i];
      ASSERT_NEAR(e_rate, e_free, 1e-9) << "t " << free_log[k].t << " channel " << i;
    }
  }
}

TEST(RateLimit, ALimitThatNeverBindsChangesNothing) {
  Scenario loose = Limited(ObserverKind::kNheso, false);
  RunStatus st_a, st_b;
  const std::vector<StepSample> a = Record(loose, &st_a);
  loose.controller.tau_rate_max = Eigen::Vector3d::Constant(1e12);
  const std::vector<StepSample> b = Record(loose, &st_b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].tau_b, b[k].tau_b) << "k " << k;
    ASSERT_EQ(a[k].x, b[k].x) << "k " << k;
  }
}

}  // namespace
}  // namespace usvtune
