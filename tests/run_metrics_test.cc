// RunSummary figures that have no value: an unstable run's max_steady_error
// is NaN (not the 0 of an empty max), and the state ranges of an open-loop
// run are the min and max of the states it visited.
#include "core/sim/run_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/sim/paper_scenario.h"

namespace usvtune {
namespace {

TEST(RunMetrics, UnstableRunHasNoSteadyError) {
  Scenario s = PaperScenario(ObserverKind::kGeso);  // leaves |e_ψ| ≤ π near 1.3 s
  s.sim.T = 10.0;
  const RunSummary m = Summarize(Simulator(s), 5.0);
  ASSERT_FALSE(m.status.stable);
  ASSERT_LT(m.status.t_fail, 5.0);  // before the steady window
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(m.channel[i].max_steady_error)) << i;
    // The whole-run figures still describe the samples up to the failure.
    EXPECT_GT(m.channel[i].iae, 0.0) << i;
    EXPECT_GT(m.channel[i].tau_rms, 0.0) << i;
  }
}

TEST(RunMetrics, StableRunKeepsItsSteadyError) {
  Scenario s = PaperScenario(ObserverKind::kHeso);
  s.sim.T = 10.0;
  const RunSummary m = Summarize(Simulator(s), 5.0);
  ASSERT_TRUE(m.status.stable);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(m.channel[i].max_steady_error));
}

TEST(RunMetrics, StateRangesAreTheMinAndMaxVisited) {
  Scenario s = PaperScenario(ObserverKind::kHeso);
  s.controller.type = ControllerOptions::Type::kOpenLoop;
  s.sim.T = 10.0;
  const Simulator sim(s);
  std::vector<State6> states;
  MetricsAccumulator acc(s.sim.Ts, s.sim.steps(), 5.0);
  const RunStatus st = sim.Run([&](const StepSample& x) {
    acc(x);
    states.push_back(x.x);
  });
  const RunSummary m = acc.Finish(st);
  for (int j = 0; j < 6; ++j) {
    double lo = states[0][j], hi = states[0][j];
    for (const State6& x : states) lo = std::min(lo, x[j]), hi = std::max(hi, x[j]);
    EXPECT_EQ(m.state_min[j], lo) << j;
    EXPECT_EQ(m.state_max[j], hi) << j;
  }
  EXPECT_LT(m.state_min[3], m.state_max[3]);  // the excitation moved it
}

}  // namespace
}  // namespace usvtune
