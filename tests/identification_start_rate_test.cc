// The equation-error start (equations.md §13.2) at the sample rates of
// issue 16 (5, 10, 20, 100 Hz) with its sensor noise, on logs from the
// independent integration of testing/foreign_log_maker.h (τ_y = 0, no
// quadratic damping), with the default (automatic) derivative window,
// chosen per channel from its noise and the rate (§13.2; its own properties
// are in identification_start_window_test.cc). Asserted: the start is plausible at
// every rate — each DOF's time constant m/D at least
// kMinTimeConstantSamples sample intervals (integrable at the log's step)
// and within a factor of the truth, and the masses and linear damping
// each within a factor of theirs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "optimizers/identification/equation_error.h"
#include "testing/foreign_log_maker.h"

namespace usvtune {
namespace {

using testing::ForeignTruth;
using testing::MakeForeignLog;

TEST(EquationErrorStart, PlausibleAtEverySampleRateWithTheIssuesNoise) {
  // "Plausible": well inside the benchmark's poor start (masses ×0.25,
  // damping ×4, every time constant 16× too short), from which the fit
  // needs 70+ iterations. Each mass and linear damping within a factor 3 of
  // the truth, each DOF's linear time constant within a factor 4, and the
  // floor of equations.md §13.2 met (m / (D + 2 D_q |ν|max) ≥ 4 Ts at the
  // largest smoothed speed, to rounding), so that the first RK4 step at the
  // log's rate is stable.
  const HullParams truth = ForeignTruth();
  for (const double rate : {5.0, 10.0, 20.0, 100.0}) {
    const IdentificationLog log = MakeForeignLog(truth, rate, 120.0, 1.0, 7);
    const std::vector<SmoothedLog> smoothed = {SmoothLog(log, SmoothingOptions{})};
    const EquationErrorResult ee = EquationErrorEstimate({log}, smoothed, {log.size()}, {}, false);
    const HullParams& s = ee.theta;
    Eigen::Vector3d vmax = Eigen::Vector3d::Zero();
    for (const Vec6d& x : smoothed[0].x) vmax = vmax.cwiseMax(x.tail<3>().cwiseAbs());
    const double Ts = 1.0 / rate;
    for (int i = 0; i < 3; ++i) {
      const char* dof = i == 0 ? "surge" : i == 1 ? "sway" : "yaw";
      for (int p : {i, 3 + i}) {
        EXPECT_LT(s[p] / truth[p], 3.0) << rate << " Hz " << HullParams::kNames[p] << " " << s[p];
        EXPECT_GT(s[p] / truth[p], 1.0 / 3.0)
            << rate << " Hz " << HullParams::kNames[p] << " " << s[p];
      }
      const double tc = s[i] / s[3 + i], tc_true = truth[i] / truth[3 + i];
      EXPECT_LT(tc / tc_true, 4.0) << rate << " Hz " << dof;
      EXPECT_GT(tc / tc_true, 0.25) << rate << " Hz " << dof;
      const double tc_fast = s[i] / (s[3 + i] + 2 * s[6 + i] * vmax[i]);
      EXPECT_GE(tc_fast, kMinTimeConstantSamples * Ts * (1 - 1e-9)) << rate << " Hz " << dof;
    }
  }
}

}  // namespace
}  // namespace usvtune
