// The observer bench with its runs in the lanes of BatchSimulator
// (analysis/observer_bench.h) against the same runs on the scalar path
// (BenchOptions::batched = false).
//
// Tolerance: none. A lane performs its scalar run's IEEE operations in the
// same order (core/sim/batch_simulator.h), and τ_w and f are evaluated per
// lane by the scalar simulator's own expressions, so every sample the log
// callback sees, and so every metric and every log byte, must be the scalar
// run's bits, as the Monte Carlo runs' figures are (monte_carlo_test). The
// unlogged runs are measured on the fly instead of from recorded samples,
// by the accumulators EvaluateBenchSamples feeds: the same sums in the
// same order, so the same bits again.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/observer_bench.h"
#include "core/sim/lanes.h"
#include "core/sim/paper_scenario.h"
#include "testing/variant_forms.h"

namespace usvtune {
namespace {

void ExpectSameBits(double a, double b, const char* what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " vs " << b;
}

void ExpectSameBits(const Eigen::Ref<const Eigen::VectorXd>& a,
                    const Eigen::Ref<const Eigen::VectorXd>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) ExpectSameBits(a[i], b[i], what);
}

// Every field a log writes.
void ExpectSameSample(const StepSample& a, const StepSample& b) {
  EXPECT_EQ(a.k, b.k);
  ExpectSameBits(a.t, b.t, "t");
  ExpectSameBits(a.x, b.x, "x");
  ExpectSameBits(a.ref.r, b.ref.r, "r");
  ExpectSameBits(a.ref.rd, b.ref.rd, "rd");
  ExpectSameBits(a.ref.rdd, b.ref.rdd, "rdd");
  ExpectSameBits(a.y, b.y, "y");
  ExpectSameBits(a.tau_b, b.tau_b, "tau_b");
  ExpectSameBits(a.u_applied, b.u_applied, "u_applied");
  ExpectSameBits(a.p_hat, b.p_hat, "p_hat");
  ExpectSameBits(a.v_hat, b.v_hat, "v_hat");
  ExpectSameBits(a.f_hat, b.f_hat, "f_hat");
  ExpectSameBits(a.tau_w, b.tau_w, "tau_w");
  ExpectSameBits(a.f, b.f, "f");
}

// A bench like configs/bench_paper.json's, shortened to 15 s: every variant
// in both forms on five scenarios (waves and noise; wind, waves and
// saturation; the paper disturbance with noise; without; waves and
// saturation), which group into batches of several lanes (three without
// limits, two with), a PID run and a run of another T (each alone,
// scalar), and one run that leaves its velocity bound in the transient (a
// fourth lane of NHESO's batch without limits: it is masked, the others
// go on).
std::vector<BenchRun> Runs() {
  std::vector<BenchRun> runs;
  WaveOptions waves;
  waves.hs_m = 0.05;
  waves.tp_s = 1.5;
  waves.direction_rad = 0.7;
  waves.seed = 3;
  WindOptions wind;
  wind.speed_m_s = 10.0;
  wind.direction_rad = 2.0;
  for (const testing::VariantForm& vf : testing::AllVariantForms()) {
    Scenario base = PaperScenario(vf.kind);
    base.controller.adrc.form = vf.form;
    base.sim.T = 15.0;
    for (int sc = 0; sc < 5; ++sc) {
      Scenario s = base;
      if (sc == 0) {
        s.disturbances = {waves};
        s.noise.std = Eigen::Vector3d(0.01, 0.01, 0.001);
        s.noise.seed = 7;
      } else if (sc == 1) {
        s.disturbances = {wind, waves};
        s.controller.tau_max = Eigen::Vector3d(20.0, 20.0, 5.0);
        s.controller.tau_rate_max = Eigen::Vector3d(40.0, 40.0, 10.0);
      } else if (sc == 2) {
        s.noise.std = Eigen::Vector3d(0.02, 0.01, 0.002);
        s.noise.seed = 11;
      } else if (sc == 4) {
        s.disturbances = {waves};
        s.controller.tau_max = Eigen::Vector3d(20.0, 20.0, 5.0);
        s.controller.tau_rate_max = Eigen::Vector3d(40.0, 40.0, 10.0);
      }
      // Every other run unlogged: measured on the fly (BenchMetricsSink),
      // against the scalar path's recorded samples.
      const bool log = runs.size() % 2 == 0;
      runs.push_back({"s" + std::to_string(sc), testing::VariantFormName(vf), s, 5.0, log});
    }
  }
  Scenario pid = runs[0].config;
  pid.controller.type = ControllerOptions::Type::kPid;
  runs.push_back({"s0", "PID", pid, 5.0, true});
  Scenario shorter = runs[1].config;
  shorter.sim.T = 10.0;
  runs.push_back({"short", runs[1].variant, shorter, 5.0, false});
  // The NHESO current-form run (variant-form 10) on the paper disturbance,
  // which starts at rest and must reach the reference's 0.5 m/s surge: a
  // 0.3 m/s bound stops it in the transient (batch_simulator_test).
  Scenario failing = runs[10 * 5 + 3].config;
  failing.sim.velocity_bound = 0.3;
  runs.push_back({"s2", "failing", failing, 5.0, false});
  return runs;
}

struct Bench {
  std::vector<BenchResult> results;
  std::vector<std::vector<StepSample>> logs;  // per run, from the callback
};

Bench RunBench(std::span<const BenchRun> runs, bool batched) {
  BenchOptions options;
  options.threads = 2;
  options.batched = batched;
  Bench out;
  out.logs.resize(runs.size());
  // Called from the workers, each run's slot by one of them only.
  out.results = RunObserverBench(runs, options, [&](std::size_t i, std::span<const StepSample> s) {
    out.logs[i].assign(s.begin(), s.end());
  });
  return out;
}

TEST(ObserverBenchBatch, BatchedRunsAreTheScalarRuns) {
  const std::vector<BenchRun> runs = Runs();
  // The runs do batch, several to a batch where kDefaultLanes > 1, and the
  // lone ones (PID, the other T) stay alone.
  const std::vector<std::vector<std::size_t>> batches = BenchBatches(runs);
  std::size_t lanes = 0, largest = 0;
  for (const auto& b : batches) {
    lanes += b.size();
    largest = std::max(largest, b.size());
    EXPECT_LE(b.size(), static_cast<std::size_t>(kDefaultLanes));
  }
  EXPECT_EQ(lanes, runs.size());
  EXPECT_EQ(largest, static_cast<std::size_t>(std::min(kDefaultLanes, 4)));
  for (const auto& b : batches)
    for (std::size_t i : b)
      if (runs[i].variant == "PID" || runs[i].scenario == "short") {
        EXPECT_EQ(b.size(), 1u);
      }

  const Bench batched = RunBench(runs, true);
  const Bench scalar = RunBench(runs, false);
  ASSERT_EQ(batched.results.size(), runs.size());
  ASSERT_EQ(scalar.results.size(), runs.size());
  ASSERT_FALSE(scalar.results.back().status.stable) << "the failing run must fail";
  EXPECT_GT(scalar.results.back().status.t_fail, 0.0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE("run " + std::to_string(i) + " " + runs[i].scenario + " " + runs[i].variant);
    const BenchResult& g = batched.results[i];
    const BenchResult& w = scalar.results[i];
    EXPECT_EQ(g.status.stable, w.status.stable);
    EXPECT_EQ(g.status.failure, w.status.failure);
    EXPECT_EQ(g.status.samples, w.status.samples);
    ExpectSameBits(g.status.t_fail, w.status.t_fail, "t_fail");
    for (int c = 0; c < 3; ++c)
      for (std::size_t m = 0; m < kBenchMetricFields.size(); ++m)
        ExpectSameBits(g.channel[c].*kBenchMetricFields[m], w.channel[c].*kBenchMetricFields[m],
                       kBenchMetricNames[m]);
    ASSERT_EQ(batched.logs[i].size(), scalar.logs[i].size());
    if (!runs[i].log) {
      EXPECT_TRUE(scalar.logs[i].empty());
      continue;
    }
    EXPECT_EQ(static_cast<long>(scalar.logs[i].size()), w.status.samples);
    for (std::size_t k = 0; k < scalar.logs[i].size(); ++k) {
      SCOPED_TRACE("k = " + std::to_string(k));
      ExpectSameSample(batched.logs[i][k], scalar.logs[i][k]);
      if (::testing::Test::HasFailure()) return;  // one sample's report is enough
    }
  }
}

}  // namespace
}  // namespace usvtune
