// A Monte Carlo campaign (equations.md §17.2): every drawn Scenario run to
// its end (or its first failing sample), on a pool of threads, each run
// into its own slot, so the runs and the statistics over them (taken in run
// order) are bit-identical for any thread count. Runs i K … i K + K − 1
// (K = kDefaultLanes, core/sim/lanes.h) go through one BatchSimulator when
// they can share it (the draws of one campaign usually can: they differ in
// hull, gains' b0, seeds), else one by one; a lane gives its scalar run's
// numbers (core/sim/batch_simulator.h), so the grouping changes no result.
//
// Per run: stability, and per channel max |e| over the whole run and over
// the steady window (run_metrics.h), the RMS error, the peak |τ|, and the
// fraction of samples with some τ_i at a limit (|τ_i| = τ_max,i, or a full
// rate step ṫ_max,i Ts from τ_k−1, equations.md §14). Over the
// campaign: P(stable) with its Wilson interval, and P50/P95/P99/max of each
// metric over the stable runs only; the unstable runs are counted apart.
#pragma once

#include <array>
#include <atomic>
#include <span>
#include <string>
#include <vector>

#include "analysis/monte_carlo_statistics.h"
#include "core/sim/run_metrics.h"
#include "core/sim/scenario.h"

namespace usvtune {

struct MonteCarloRun {
  RunStatus status;
  RunSummary summary;                 // run_metrics.h: RMS error, steady max |e|, …
  std::array<double, 3> max_error{};  // max |e| over all the samples [m, m, rad]
  std::array<double, 3> peak_tau{};   // max |τ| [N, N, N m]
  double saturated_fraction =
      0.0;  // samples with some τ_i at a limit (magnitude or rate), / samples
  // max_i max_steady_error_i / error_bound_i: how close the run came to
  // failing in its steady window, comparable across channels of different
  // units (the worst-draw rule); not used for an unstable run.
  double severity = 0.0;
};

struct MonteCarloOptions {
  int threads = 0;            // worker threads; 0: std::thread::hardware_concurrency()
  double steady_start = 0.0;  // start of the steady window of max_steady_error [s]
  // Polled between batches of runs: once set, no further run starts; the
  // runs not started are left default (the caller discards them).
  const std::atomic<bool>* stop = nullptr;
};

// One run of `scenario` (throws std::invalid_argument when it is invalid).
MonteCarloRun RunMonteCarloCase(const Scenario& scenario, double steady_start);

// Every scenario, in order; the first exception of a run is rethrown.
std::vector<MonteCarloRun> RunMonteCarlo(std::span<const Scenario> scenarios,
                                         const MonteCarloOptions& options);

// One metric of a run: a name ("max_error"), a channel (0, 1, 2, or −1 for
// a whole-run figure) and its value.
struct MonteCarloMetric {
  std::string name;
  int channel = -1;
  double (*value)(const MonteCarloRun&, int channel) = nullptr;
};

// max_error, max_steady_error, rms_error, peak_tau per channel, and
// saturated_fraction: the metrics the summary reports, in this order.
const std::vector<MonteCarloMetric>& MonteCarloMetrics();

struct MetricPercentiles {
  std::string name;
  int channel = -1;
  // Type-7 percentiles over the stable runs; NaN when none is stable.
  double p50 = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
};

struct MonteCarloSummary {
  Proportion stable;  // P(stable) = s / n with its 95 % Wilson interval (17.1)
  long unstable = 0;
  // The worst draw: the first unstable run if there is one, else the stable
  // run of largest severity (the first of equals).
  long worst = 0;
  std::vector<MetricPercentiles> metrics;  // MonteCarloMetrics() order
};

// Throws std::invalid_argument when `runs` is empty.
MonteCarloSummary SummarizeMonteCarlo(std::span<const MonteCarloRun> runs);

}  // namespace usvtune
