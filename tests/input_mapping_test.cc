// Virtual input → body force (equations.md §6, core/control/input_mapping.h):
//   rotated: τ = M̂ J(ψ)ᵀ U, and back U = J(ψ) M̂⁻¹ τ;
//   diagonal: τ = M̂ U;
//   saturation clips τ per axis, the rate limit clips its step from the
//   previous period's force (equations.md §14), and u_applied is the
//   virtual input of the clipped force exactly (so the observer does not
//   wind up).
#include "core/control/input_mapping.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/model/random.h"
#include "core/model/vessel_model.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::RelNear;

const Eigen::Vector3d kMass(21.8, 13.8, 0.78);  // M̂ of the paper preset

Eigen::Matrix3d J(double psi) {
  Eigen::Matrix3d j;
  j << std::cos(psi), -std::sin(psi), 0, std::sin(psi), std::cos(psi), 0, 0, 0, 1;
  return j;
}

// A product of a 3×3 rotation and a diagonal: ≲ 4 roundings on terms of
// size |M̂||U|, so 1e-14 of that scale.
constexpr double kMapTol = 1e-14;

TEST(InputMapping, RotatedMapsThroughTransposedRotation) {
  const InputMapper mapper(InputMapping::kRotated, kMass);
  Rng rng(2024);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d u(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    const double psi = rng.Uniform(-10, 10);  // unwrapped headings too
    const MappedInput m = mapper.Map(u, psi);
    const Eigen::Vector3d want = kMass.asDiagonal() * (J(psi).transpose() * u);
    const double scale = kMass.maxCoeff() * u.cwiseAbs().sum();
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(RelNear(m.tau_b[i], want[i], kMapTol, scale));
    // No saturation: the applied virtual input is U itself.
    ASSERT_EQ(m.u_applied, u);
    // Inverse: J(ψ) M̂⁻¹ τ gives U back.
    const Eigen::Vector3d back = J(psi) * m.tau_b.cwiseQuotient(kMass);
    for (int i = 0; i < 3; ++i)
      ASSERT_TRUE(RelNear(back[i], u[i], kMapTol, u.cwiseAbs().sum() * 2));
  }
}

TEST(InputMapping, RotatedInputGainIsExactAtAnyHeading) {
  // With the plant equal to the model and ν = 0 (no Coriolis, no damping),
  // the earth-frame acceleration η̈ = J(ψ) M⁻¹ τ is U itself: b = b̂ = 1.
  HullParams p = PaperHull();
  const InputMapper mapper(InputMapping::kRotated, Eigen::Vector3d(p.m11, p.m22, p.m33));
  for (double psi : {0.0, 0.5, 1.7, -2.9, 12.0}) {
    const Eigen::Vector3d u(0.4, -1.1, 0.3);
    const Eigen::Vector3d tau = mapper.Map(u, psi).tau_b;
    const Eigen::Vector3d acc = J(psi) * BodyAcceleration<double>(p, Eigen::Vector3d::Zero(), tau);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(RelNear(acc[i], u[i], kMapTol, 2.0)) << psi;
  }
  // The diagonal mapping is only right at ψ = 0: at ψ = π/2 a surge demand
  // comes out as sway (the paper's small-yaw assumption).
  const InputMapper diag(InputMapping::kDiagonal, Eigen::Vector3d(p.m11, p.m22, p.m33));
  const Eigen::Vector3d tau = diag.Map(Eigen::Vector3d(1, 0, 0), std::numbers::pi / 2).tau_b;
  const Eigen::Vector3d acc =
      J(std::numbers::pi / 2) * BodyAcceleration<double>(p, Eigen::Vector3d::Zero(), tau);
  EXPECT_NEAR(acc[0], 0.0, 1e-15);
  EXPECT_NEAR(acc[1], 1.0, 1e-15);
}

TEST(InputMapping, DiagonalIsMassTimesU) {
  const InputMapper mapper(InputMapping::kDiagonal, kMass);
  for (double psi : {0.0, 0.8, -3.0}) {  // heading is ignored
    const Eigen::Vector3d u(1.5, -0.25, 2.0);
    const MappedInput m = mapper.Map(u, psi);
    EXPECT_EQ(m.tau_b, Eigen::Vector3d(21.8 * 1.5, 13.8 * -0.25, 0.78 * 2.0));
    EXPECT_EQ(m.u_applied, u);
  }
}

TEST(InputMapping, SaturationClipsAndReportsTheAppliedInput) {
  const Eigen::Vector3d tau_max(10.0, 5.0, 1.0);
  Rng rng(77);
  for (InputMapping mapping : {InputMapping::kRotated, InputMapping::kDiagonal}) {
    const InputMapper sat(mapping, kMass, ActuatorLimits{tau_max, std::nullopt});
    const InputMapper raw(mapping, kMass);
    int clipped_cases = 0;
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::Vector3d u(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5), rng.Uniform(-3, 3));
      const double psi = rng.Uniform(-4, 4);
      const MappedInput m = sat.Map(u, psi);
      const Eigen::Vector3d unclipped = raw.Map(u, psi).tau_b;
      bool clipped = false;
      for (int i = 0; i < 3; ++i) {
        // τ_sat = clamp(τ, −τ_max, τ_max) per axis, exactly.
        ASSERT_EQ(m.tau_b[i], std::clamp(unclipped[i], -tau_max[i], tau_max[i]));
        ASSERT_LE(std::abs(m.tau_b[i]), tau_max[i]);
        clipped |= std::abs(unclipped[i]) > tau_max[i];
      }
      clipped_cases += clipped;
      if (!clipped) {
        ASSERT_EQ(m.u_applied, u);  // untouched when nothing was clipped
        continue;
      }
      // u_applied maps forward to the clipped force: M̂ J(ψ)ᵀ u_applied = τ_sat
      // (diagonal: M̂ u_applied = τ_sat), to rounding of the round trip.
      const Eigen::Vector3d forward = raw.Map(m.u_applied, psi).tau_b;
      for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(RelNear(forward[i], m.tau_b[i], kMapTol * 4, tau_max.maxCoeff()))
            << "axis " << i;
      // And u_applied is J M̂⁻¹ τ_sat (or M̂⁻¹ τ_sat).
      const Eigen::Vector3d a = m.tau_b.cwiseQuotient(kMass);
      const Eigen::Vector3d want =
          mapping == InputMapping::kRotated ? Eigen::Vector3d(J(psi) * a) : a;
      for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(RelNear(m.u_applied[i], want[i], kMapTol, a.cwiseAbs().sum()));
    }
    // The sample really exercises both branches.
    EXPECT_GT(clipped_cases, 100);
    EXPECT_LT(clipped_cases, 500);
  }
}

TEST(InputMapping, RateLimitStepsFromThePreviousForceThenSaturates) {
  // (14.1): τ_k = clamp(τ_cmd, τ_k−1 ± ṫ_max Ts), then |τ_k| ≤ τ_max.
  const Eigen::Vector3d tau_max(10.0, 5.0, 1.0), rate(40.0, 20.0, 4.0);
  const double Ts = 0.05;  // steps of 2 N, 1 N, 0.2 N m
  Rng rng(78);
  for (InputMapping mapping : {InputMapping::kRotated, InputMapping::kDiagonal}) {
    const InputMapper lim(mapping, kMass, ActuatorLimits{tau_max, rate}, Ts);
    const InputMapper raw(mapping, kMass);
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();  // τ_−1 = 0
    int rate_bound = 0, sat_bound = 0;
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::Vector3d u(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5), rng.Uniform(-3, 3));
      const double psi = rng.Uniform(-4, 4);
      const MappedInput m = lim.Map(u, psi, prev);
      const Eigen::Vector3d cmd = raw.Map(u, psi).tau_b;
      for (int i = 0; i < 3; ++i) {
        const double step = rate[i] * Ts;
        ASSERT_EQ(m.tau_b[i], std::clamp(std::clamp(cmd[i], prev[i] - step, prev[i] + step),
                                         -tau_max[i], tau_max[i]));
        // prev is feasible, so the step bound holds exactly after both clamps.
        ASSERT_LE(std::abs(m.tau_b[i] - prev[i]), step * (1 + 1e-15));
        rate_bound += std::abs(cmd[i] - prev[i]) > step;
        sat_bound += std::abs(m.tau_b[i]) == tau_max[i];
      }
      // The observer's input is the applied force's virtual input.
      const Eigen::Vector3d forward = raw.Map(m.u_applied, psi).tau_b;
      for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(RelNear(forward[i], m.tau_b[i], kMapTol * 4, tau_max.maxCoeff()));
      prev = m.tau_b;
    }
    // Both limits bind in the sample.
    EXPECT_GT(rate_bound, 100);
    EXPECT_GT(sat_bound, 10);
  }
}

}  // namespace
}  // namespace usvtune
