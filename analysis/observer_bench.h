// The observer benchmark engine behind `usvtune bench`: a list of
// closed-loop runs (variants × scenarios, and the studies' extra runs),
// simulated on std::thread workers, each reduced to the per-channel
// benchmark metrics:
//
//   max_steady_error, rms_error, iae, effort   core/sim/run_metrics.h (as `simulate --summary`)
//   fhat_error_rms, rate_rms, noise_gain,
//   peak_tau_1s                                analysis/observer_metrics.h
//
// f̂ − f uses the simulator's true total disturbance f = η̈ − b0 U
// (StepSample::f, equations.md §6–§8); the noise gain uses the position estimate p̂
// against the true position and the scenario's noise σ.
//
// Runs that can share a BatchSimulator (core/sim/batch_simulator.h: ADRC,
// the same time grid, observer structure, mapping and limit flags; the
// matrix's variant on the scenarios of one limit setting, the ω0 sweep, one
// Ts of the discretization study) are stepped together, one lane per run,
// up to kDefaultLanes per batch (issue 12 point 2); the others (PID, open
// loop, a lone run) run on the scalar Simulator. A lane performs its scalar
// run's IEEE operations in the same order, τ_w and f included, so its
// samples, metrics and logs are the scalar run's bits: the grouping changes
// no result. A run that is not logged is measured on the fly, sample by
// sample, by the accumulators that EvaluateBenchSamples feeds with a
// recorded run (observer_metrics.h: one definition of each metric, the
// same sums in the same order, the same bits), so that a batch of long
// runs does not hold K runs' samples.
//
// Results come back in the order of the runs whatever the thread count:
// every run is independent (its own lane or Simulator, its own seeded
// noise), the threads take whole batches, and a worker only writes slot i
// of the result vector for the runs i of the batches it took.
// No JSON, no files: a caller that wants the per-run logs passes a callback.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/sim/run_metrics.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {

struct BenchRun {
  std::string scenario;       // scenario name
  std::string variant;        // label: LESO … NHESO or e.g. "HESO[1+2]" (no commas)
  Scenario config;            // everything the run needs
  double steady_start = 0.0;  // start of the steady window [s]
  bool log = false;           // hand the samples to the log callback
};

struct ChannelBenchMetrics {
  double max_steady_error = 0.0;  // max |e| for t ≥ steady_start (Table 3) [m or rad]
  double rms_error = 0.0;         // over the whole run [m or rad]
  double iae = 0.0;               // ∫ |e| dt [m s or rad s]
  double fhat_error_rms = 0.0;  // RMS(f̂ − f) for t ≥ steady_start [m/s² or rad/s²]; NaN for a PID
  double effort = 0.0;          // ∫ τ² dt [N² s or (N m)² s]
  double rate_rms = 0.0;        // RMS(Δτ/Ts) [N/s or N m/s]
  double noise_gain = 0.0;   // std(p̂ − p) / σ for t ≥ steady_start; NaN without noise
  double peak_tau_1s = 0.0;  // max |τ| for t ≤ 1 s [N or N m]
};

// A run that left the bounds (status.stable false) has no complete steady
// window: its max_steady_error, fhat_error_rms and noise_gain are NaN; the
// other metrics cover the samples up to the failure, as in the simulate
// summary.
struct BenchResult {
  RunStatus status;
  std::array<ChannelBenchMetrics, 3> channel;
};

// The metric names in the order of ChannelBenchMetrics, as results.csv
// writes them, and the field each names.
inline constexpr std::array<const char*, 8> kBenchMetricNames = {
    "max_steady_error", "rms_error", "iae",        "fhat_error_rms",
    "effort",           "rate_rms",  "noise_gain", "peak_tau_1s"};
inline constexpr std::array<double ChannelBenchMetrics::*, 8> kBenchMetricFields = {
    &ChannelBenchMetrics::max_steady_error,
    &ChannelBenchMetrics::rms_error,
    &ChannelBenchMetrics::iae,
    &ChannelBenchMetrics::fhat_error_rms,
    &ChannelBenchMetrics::effort,
    &ChannelBenchMetrics::rate_rms,
    &ChannelBenchMetrics::noise_gain,
    &ChannelBenchMetrics::peak_tau_1s};

// Called from a worker thread with the index of the run and all its
// samples (StepSample::tau_w and ::f filled in) when BenchRun::log is set.
// It may throw; RunObserverBench then stops handing out runs and rethrows
// the first exception once the workers have joined.
using BenchLogCallback = std::function<void(std::size_t run, std::span<const StepSample> samples)>;

struct BenchOptions {
  int threads = 0;  // worker threads; 0: std::thread::hardware_concurrency()
  // Compatible runs in the lanes of a BatchSimulator (same bits as the
  // scalar runs). False: one scalar Simulator per run, the reference path
  // (tests, timing). Not a config field.
  bool batched = true;
  // Polled between batches of runs: once set, no further run starts and the call
  // returns when the running ones end, with the results of the runs not
  // started left default (the caller discards them).
  const std::atomic<bool>* stop = nullptr;
};

// The metrics of one run's samples (pure: the same samples, the same
// numbers).
BenchResult EvaluateBenchSamples(const BenchRun& run, const RunStatus& status,
                                 std::span<const StepSample> samples);

// Simulates one run, recording its samples into `samples` (cleared first).
BenchResult RunBenchCase(const BenchRun& run, std::vector<StepSample>* samples);

// The batches RunObserverBench steps: each a list of indices into `runs`,
// in run order, at most kDefaultLanes long, every run in exactly one. The
// runs of a batch can share a BatchSimulator (first fit: a run joins the
// first unfilled batch whose first run it is compatible with); a batch of
// one runs on the scalar Simulator, as does every run that cannot batch.
// The disturbances are not built here: one that cannot batch (a table over
// kMaxDisturbanceTableBytes) is found when its batch's simulator is built,
// and that batch then runs on the scalar path (the same bits, slower).
std::vector<std::vector<std::size_t>> BenchBatches(std::span<const BenchRun> runs);

std::vector<BenchResult> RunObserverBench(std::span<const BenchRun> runs,
                                          const BenchOptions& options = {},
                                          const BenchLogCallback& on_log = nullptr);

}  // namespace usvtune
