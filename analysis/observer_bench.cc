#include "analysis/observer_bench.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "analysis/observer_metrics.h"
#include "core/sim/batch_simulator.h"
#include "core/sim/lanes.h"

namespace usvtune {
namespace {

// The bench metrics that are the run summary's own (core/sim/run_metrics.h).
void CopySummaryMetrics(const ChannelMetrics& c, ChannelBenchMetrics* m) {
  m->max_steady_error = c.max_steady_error;
  m->rms_error = c.rms_error;
  m->iae = c.iae;
  m->effort = c.effort;
}

// Keeps every sample, with τ_w and the true total disturbance f, which the
// simulator computes only for sinks that ask for them.
struct RecordingSink {
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;
  std::vector<StepSample>* samples;
  void operator()(const StepSample& s) const { samples->push_back(s); }
};

// The bench metrics of one run, fed its samples one at a time: the run
// summary's MetricsAccumulator and, per channel, observer_metrics.h's
// accumulators. EvaluateBenchSamples feeds it the recorded samples and a
// run that nobody logs feeds it on the fly, so both are the same sums in
// the same order (the same bits) and the unlogged run keeps no samples
// (only p̂ − p of a noisy channel's steady window, NoiseGain's two passes).
class BenchMetricsSink {
 public:
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;

  explicit BenchMetricsSink(const BenchRun& run)
      : run_(&run),
        Ts_(run.config.sim.Ts),
        summary_(run.config.sim.Ts, run.config.sim.steps(), run.steady_start),
        rate_{RateRmsAccumulator(Ts_), RateRmsAccumulator(Ts_), RateRmsAccumulator(Ts_)},
        noise_{NoiseGainOf(run, 0), NoiseGainOf(run, 1), NoiseGainOf(run, 2)} {}

  void operator()(const StepSample& s) {
    summary_(s);
    const bool steady = InSteadyWindow(s.t, run_->steady_start, Ts_);
    // PeakAbsUntil's window ends at the first sample past 1 s.
    peaking_ = peaking_ && InStartWindow(s.t, 1.0, Ts_);
    for (int i = 0; i < 3; ++i) {
      rate_[i].Add(s.tau_b[i]);
      if (steady) {
        fhat_[i].Add(s.f_hat[i] - s.f[i]);
        noise_[i].Add(s.p_hat[i] - s.x[i]);
      }
      if (peaking_) peak_[i].Add(s.tau_b[i]);
    }
  }

  BenchResult Finish(const RunStatus& status) const {
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    const RunSummary summary = summary_.Finish(status);
    BenchResult out;
    out.status = status;
    for (int i = 0; i < 3; ++i) {
      ChannelBenchMetrics& m = out.channel[i];
      CopySummaryMetrics(summary.channel[i], &m);
      // The PID estimates no disturbance (it logs f̂ = 0): no estimation error.
      m.fhat_error_rms =
          run_->config.controller.type == ControllerOptions::Type::kPid ? kNan : fhat_[i].Value();
      m.rate_rms = rate_[i].Value();
      m.noise_gain = noise_[i].Value();
      m.peak_tau_1s = peak_[i].Value();
      // A run that stopped early has no (complete) steady window.
      if (!status.stable) m.max_steady_error = m.fhat_error_rms = m.noise_gain = kNan;
    }
    return out;
  }

 private:
  // Room for every sample of the run: the steady window is at most that.
  static NoiseGainAccumulator NoiseGainOf(const BenchRun& run, int i) {
    return NoiseGainAccumulator(run.config.noise.std[i],
                                static_cast<std::size_t>(run.config.sim.steps()) + 1);
  }

  const BenchRun* run_;
  double Ts_;
  MetricsAccumulator summary_;
  bool peaking_ = true;
  std::array<RateRmsAccumulator, 3> rate_;
  std::array<RmsAccumulator, 3> fhat_{};
  std::array<NoiseGainAccumulator, 3> noise_;
  std::array<PeakAbsAccumulator, 3> peak_{};
};

// The lanes of a batch, each active lane's sample as its scalar run's
// StepSample: into that lane's record when its run is logged, else into
// its BenchMetricsSink.
template <int K>
struct BatchBenchSink {
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;
  std::vector<std::vector<StepSample>>* samples;          // one per used lane
  std::vector<std::optional<BenchMetricsSink>>* metrics;  // set: not logged
  void operator()(const BatchSample<K>& b) const {
    // Filled on the stack and copied, as the scalar sink copies: an
    // emplace_back would zero every new sample first (its in-class
    // initializers) and then overwrite it, which cost as much as the step.
    StepSample one;
    for (std::size_t l = 0; l < samples->size(); ++l) {
      if (!b.active[static_cast<int>(l)]) continue;
      LaneSample(b, static_cast<int>(l), &one);
      if ((*metrics)[l])
        (*(*metrics)[l])(one);
      else
        (*samples)[l].push_back(one);
    }
  }
};

// The runs `batch` of `runs` into their slots of `results`: on one
// BatchSimulator when there are several, else (or should the simulator
// refuse them) one by one on the scalar path. A logged run's samples are
// kept for the callback; the others are measured on the fly
// (BenchMetricsSink), so that K lanes of long runs do not each hold their
// samples. `samples` is the worker's storage, one record per lane, reused
// from batch to batch.
void RunBatch(std::span<const BenchRun> runs, std::span<const std::size_t> batch,
              std::vector<std::vector<StepSample>>* samples, std::vector<BenchResult>* results,
              const BenchLogCallback& on_log) {
  constexpr int K = kDefaultLanes;
  std::optional<BatchSimulator<K>> sim;
  if (batch.size() > 1) {
    std::vector<const Scenario*> group;
    for (std::size_t i : batch) group.push_back(&runs[i].config);
    try {
      sim.emplace(group);
    } catch (const std::invalid_argument&) {
      // BenchBatches checked them compatible; the scalar path names any error.
    }
  }
  if (!sim) {
    samples->resize(std::max<std::size_t>(samples->size(), 1));
    for (std::size_t i : batch) {
      if (runs[i].log && on_log) {
        (*results)[i] = RunBenchCase(runs[i], &samples->front());
        on_log(i, samples->front());
      } else {
        const Simulator simulator(runs[i].config);
        BenchMetricsSink metrics(runs[i]);
        const RunStatus status = simulator.Run(metrics);
        (*results)[i] = metrics.Finish(status);
      }
    }
    return;
  }
  samples->resize(batch.size());
  std::vector<std::optional<BenchMetricsSink>> metrics(batch.size());
  for (std::size_t l = 0; l < batch.size(); ++l) {
    const BenchRun& run = runs[batch[l]];
    (*samples)[l].clear();
    if (run.log && on_log)
      (*samples)[l].reserve(static_cast<std::size_t>(run.config.sim.steps()) + 1);
    else
      metrics[l].emplace(run);
  }
  const std::array<RunStatus, K> status = sim->Run(BatchBenchSink<K>{samples, &metrics});
  for (std::size_t l = 0; l < batch.size(); ++l) {
    const std::size_t i = batch[l];
    if (metrics[l]) {
      (*results)[i] = metrics[l]->Finish(status[l]);
    } else {
      (*results)[i] = EvaluateBenchSamples(runs[i], status[l], (*samples)[l]);
      on_log(i, (*samples)[l]);
    }
  }
}

}  // namespace

BenchResult EvaluateBenchSamples(const BenchRun& run, const RunStatus& status,
                                 std::span<const StepSample> samples) {
  // The four figures of the simulate summary come from its accumulator
  // (inside the sink), so bench and `simulate --summary` agree to the bit.
  BenchMetricsSink metrics(run);
  for (const StepSample& s : samples) metrics(s);
  return metrics.Finish(status);
}

BenchResult RunBenchCase(const BenchRun& run, std::vector<StepSample>* samples) {
  const Simulator simulator(run.config);
  samples->clear();
  samples->reserve(static_cast<std::size_t>(run.config.sim.steps()) + 1);
  const RunStatus status = simulator.Run(RecordingSink{samples});
  return EvaluateBenchSamples(run, status, *samples);
}

std::vector<std::vector<std::size_t>> BenchBatches(std::span<const BenchRun> runs) {
  constexpr std::size_t K = kDefaultLanes;
  struct Open {
    batch_detail::Lane first;  // the batch's lane 0, which every run must match
    std::vector<std::size_t> runs;
  };
  std::vector<Open> open;
  std::vector<std::vector<std::size_t>> batches;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    batch_detail::Lane lane;
    try {
      // Without its disturbance: the tables are built by the workers, in
      // parallel with other batches, not here on one thread before any
      // starts (bench_paper's wave tables were 43 ms of a 0.31 s matrix).
      lane = batch_detail::MakeLane(runs[i].config, /*with_disturbance=*/false);
    } catch (const std::invalid_argument&) {
      // Not batchable (PID, open loop, an untabulated time-dependent
      // disturbance) or invalid: alone, on the scalar path.
      batches.push_back({i});
      continue;
    }
    bool placed = false;
    for (Open& o : open) {
      if (o.runs.size() >= K || !batch_detail::Differ(o.first, lane).empty()) continue;
      o.runs.push_back(i);
      placed = true;
      break;
    }
    if (!placed) open.push_back({std::move(lane), {i}});
  }
  for (Open& o : open) batches.push_back(std::move(o.runs));
  // In run order of their first runs, so that the early runs start first.
  std::sort(batches.begin(), batches.end(),
            [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return batches;
}

std::vector<BenchResult> RunObserverBench(std::span<const BenchRun> runs,
                                          const BenchOptions& options,
                                          const BenchLogCallback& on_log) {
  std::vector<BenchResult> results(runs.size());
  std::vector<std::vector<std::size_t>> batches;
  if (options.batched) {
    batches = BenchBatches(runs);
  } else {
    for (std::size_t i = 0; i < runs.size(); ++i) batches.push_back({i});
  }
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max<int>(1, static_cast<int>(batches.size())));

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto worker = [&] {
    std::vector<std::vector<StepSample>> samples;
    const auto stopped = [&] { return options.stop && options.stop->load(); };
    for (std::size_t b; !failed.load() && !stopped() && (b = next.fetch_add(1)) < batches.size();) {
      try {
        if (options.batched) {
          RunBatch(runs, batches[b], &samples, &results, on_log);
        } else {
          // Today's reference path: each run recorded, then measured.
          samples.resize(1);
          const std::size_t i = batches[b].front();
          results[i] = RunBenchCase(runs[i], &samples.front());
          if (runs[i].log && on_log) on_log(i, samples.front());
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed.store(true);
      }
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < threads; ++w) pool.emplace_back(worker);
    for (std::thread& th : pool) th.join();
  }
  if (first_error) std::rethrow_exception(first_error);
  return results;
}

}  // namespace usvtune
