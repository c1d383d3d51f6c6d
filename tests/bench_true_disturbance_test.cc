// The simulator's true total disturbance f = η̈ − b0 U (StepSample::f,
// equations.md §6–§8), which the bench compares f̂ with:
//   - it is η̈ under the held input: the forward difference of η̇ = J(ψ) ν
//     over one period, minus b0 U_k, agrees with f_k to the forward
//     difference's own error ½ Ts |d f/dt|;
//   - it is what the observer estimates: HESO's f̂ tracks it on the paper
//     scenario to a small fraction of its size;
//   - asking for it changes nothing else in the run.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/model/vessel_model.h"
#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"
#include "testing/paper_on_reference.h"

namespace usvtune {
namespace {

struct Recorder {
  static constexpr bool kWantsTrueDisturbance = true;
  std::vector<StepSample>* out;
  void operator()(const StepSample& s) const { out->push_back(s); }
};
struct PlainRecorder {
  std::vector<StepSample>* out;
  void operator()(const StepSample& s) const { out->push_back(s); }
};

Scenario FromReference(ObserverKind kind, double Ts, double T) {
  Scenario sc = testing::PaperScenarioOnReference(kind);
  sc.sim.Ts = Ts;
  sc.sim.T = T;
  return sc;
}

Eigen::Vector3d EarthVelocity(const StepSample& s) {
  const Eigen::Vector3d nu = s.x.tail<3>();
  return RotateBodyToEarth(s.x[2], nu);
}

TEST(TrueDisturbance, IsTheEarthAccelerationMinusTheInput) {
  // A turning vessel (r = 0.2 rad/s at 1 m/s on a 5 m circle), so that the
  // J̇ν term of η̈ is ≈ 0.2 m/s² and a wrong sign or frame in it shows.
  const double Ts = 1e-3;
  Scenario sc = FromReference(ObserverKind::kHeso, Ts, 3.0);
  sc.reference.type = ReferenceOptions::Type::kCircle;
  sc.reference.radius = 5.0;
  sc.reference.speed = 1.0;
  sc.sim.initial_state << 0.0, 0.0, 0.0, 1.0, 0.0, 0.2;
  const Simulator sim(sc);
  std::vector<StepSample> s;
  ASSERT_TRUE(sim.Run(Recorder{&s}).stable);
  for (int i = 0; i < 3; ++i) {
    // The forward difference is the mean of η̈ over [t_k, t_k+1), f_k + b0 U_k
    // at its left end: they differ by about ½ |Δf| per step. Bound it by the
    // largest one-step change of f over the run (twice the expected error),
    // plus rounding of the difference quotient (≈ 1e-16 |η̇| / Ts).
    // After the first second: the start's input jumps (the observer's
    // transient) would only loosen the bound.
    const std::size_t k0 = static_cast<std::size_t>(1.0 / Ts);
    double max_step = 0.0;
    for (std::size_t k = k0 + 1; k < s.size(); ++k)
      max_step = std::max(max_step, std::abs(s[k].f[i] - s[k - 1].f[i]));
    const double tol = max_step + 1e-11;
    double worst = 0.0, size = 0.0;
    for (std::size_t k = k0; k + 1 < s.size(); ++k) {
      const double fd =
          (EarthVelocity(s[k + 1])[i] - EarthVelocity(s[k])[i]) / Ts - s[k].u_applied[i];  // b0 = 1
      worst = std::max(worst, std::abs(fd - s[k].f[i]));
      size = std::max(size, std::abs(s[k].f[i]));
    }
    EXPECT_LE(worst, tol) << "channel " << i;
    RecordProperty("worst_" + std::to_string(i),
                   std::to_string(worst) + " tol " + std::to_string(tol));
    // Not vacuous: f is far larger than the tolerance.
    EXPECT_GT(size, 100 * tol) << "channel " << i;
  }
}

TEST(TrueDisturbance, HesoEstimatesIt) {
  const Simulator sim(FromReference(ObserverKind::kHeso, 0.01, 60.0));
  std::vector<StepSample> s;
  ASSERT_TRUE(sim.Run(Recorder{&s}).stable);
  for (int i = 0; i < 3; ++i) {
    double err2 = 0.0, f2 = 0.0;
    long n = 0;
    for (const StepSample& x : s)
      if (x.t >= 30.0) {
        err2 += (x.f_hat[i] - x.f[i]) * (x.f_hat[i] - x.f[i]);
        f2 += x.f[i] * x.f[i];
        ++n;
      }
    // At ω0 = 10 the observer follows the unit-frequency disturbance to a few
    // per cent; a wrong frame or sign in f would leave an O(1) ratio.
    EXPECT_LT(std::sqrt(err2 / n), 0.05 * std::sqrt(f2 / n)) << "channel " << i;
  }
}

TEST(TrueDisturbance, AskingForItLeavesTheRunUnchanged) {
  const Simulator sim(FromReference(ObserverKind::kNgeso, 0.01, 5.0));
  std::vector<StepSample> with, without;
  sim.Run(Recorder{&with});
  sim.Run(PlainRecorder{&without});
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t k = 0; k < with.size(); ++k) {
    ASSERT_EQ(with[k].x, without[k].x) << k;
    ASSERT_EQ(with[k].tau_b, without[k].tau_b) << k;
    ASSERT_EQ(with[k].f_hat, without[k].f_hat) << k;
    EXPECT_EQ(without[k].f, Eigen::Vector3d::Zero());
  }
}

}  // namespace
}  // namespace usvtune
