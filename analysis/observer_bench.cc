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

// EvaluateBenchSamples on the fly, for a run whose samples nobody keeps:
// the same sums in the same order (observer_metrics.h's loops, unrolled
// over the samples), so the same bits, without the run's samples in
// memory. NoiseGain's two passes keep only p̂ − p of the steady window.
class BenchMetricsSink {
 public:
  static constexpr bool kWantsDisturbance = true;
  static constexpr bool kWantsTrueDisturbance = true;

  explicit BenchMetricsSink(const BenchRun& run)
      : run_(&run),
        Ts_(run.config.sim.Ts),
        summary_(run.config.sim.Ts, run.config.sim.steps(), run.steady_start) {
    for (int i = 0; i < 3; ++i) {
      noisy_[i] = run.config.noise.std[i] > 0.0;
      if (noisy_[i]) p_error_[i].reserve(static_cast<std::size_t>(run.config.sim.steps()) + 1);
    }
  }

  void operator()(const StepSample& s) {
    summary_(s);
    const bool steady = InSteadyWindow(s.t, run_->steady_start, Ts_);
    // PeakAbsUntil stops at the first sample past 1 s.
    peaking_ = peaking_ && s.t <= 1.0 + 1e-9 * Ts_;
    for (int i = 0; i < 3; ++i) {
      if (samples_ > 0) {
        const double rate = (s.tau_b[i] - tau_prev_[i]) / Ts_;
        rate2_[i] += rate * rate;
      }
      tau_prev_[i] = s.tau_b[i];
      if (steady) {
        const double d = s.f_hat[i] - s.f[i];
        fhat2_[i] += d * d;
        if (noisy_[i]) p_error_[i].push_back(s.p_hat[i] - s.x[i]);
      }
      if (peaking_)
        peak_[i] =
            std::isnan(peak_[i]) ? std::abs(s.tau_b[i]) : std::max(peak_[i], std::abs(s.tau_b[i]));
    }
    steady_ += steady;
    ++samples_;
  }

  BenchResult Finish(const RunStatus& status) const {
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    const RunSummary summary = summary_.Finish(status);
    BenchResult out;
    out.status = status;
    for (int i = 0; i < 3; ++i) {
      ChannelBenchMetrics& m = out.channel[i];
      CopySummaryMetrics(summary.channel[i], &m);
      m.fhat_error_rms = run_->config.controller.type == ControllerOptions::Type::kPid || !steady_
                             ? kNan
                             : std::sqrt(fhat2_[i] / steady_);
      m.rate_rms = samples_ < 2 ? kNan : std::sqrt(rate2_[i] / static_cast<double>(samples_ - 1));
      m.noise_gain = NoiseGainOf(p_error_[i], run_->config.noise.std[i]);
      m.peak_tau_1s = peak_[i];
      if (!status.stable) m.max_steady_error = m.fhat_error_rms = m.noise_gain = kNan;
    }
    return out;
  }

 private:
  // NoiseGain's passes over the kept p̂ − p.
  static double NoiseGainOf(const std::vector<double>& d, double sigma) {
    if (!(sigma > 0.0) || d.empty()) return std::numeric_limits<double>::quiet_NaN();
    double mean = 0.0;
    for (double e : d) mean += e;
    const long n = static_cast<long>(d.size());
    mean /= n;
    double var = 0.0;
    for (double e : d) {
      const double c = e - mean;
      var += c * c;
    }
    return std::sqrt(var / n) / sigma;
  }

  const BenchRun* run_;
  double Ts_;
  MetricsAccumulator summary_;
  long samples_ = 0, steady_ = 0;
  bool peaking_ = true;
  std::array<double, 3> tau_prev_{}, rate2_{}, fhat2_{};
  std::array<double, 3> peak_{std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::quiet_NaN()};
  std::array<bool, 3> noisy_{};
  std::array<std::vector<double>, 3> p_error_;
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
  const SimOptions& sim = run.config.sim;
  const double Ts = sim.Ts;
  // The four figures of the simulate summary come from the same
  // accumulator, so bench and `simulate --summary` agree to the bit.
  MetricsAccumulator acc(Ts, sim.steps(), run.steady_start);
  for (const StepSample& s : samples) acc(s);
  const RunSummary summary = acc.Finish(status);

  BenchResult out;
  out.status = status;
  const std::size_t n = samples.size();
  std::vector<double> t(n), tau(n), f_hat(n), f(n), p_hat(n), p(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = samples[k].t;
  for (int i = 0; i < 3; ++i) {
    for (std::size_t k = 0; k < n; ++k) {
      const StepSample& s = samples[k];
      tau[k] = s.tau_b[i];
      f_hat[k] = s.f_hat[i];
      f[k] = s.f[i];
      p_hat[k] = s.p_hat[i];
      p[k] = s.x[i];
    }
    ChannelBenchMetrics& m = out.channel[i];
    CopySummaryMetrics(summary.channel[i], &m);
    // The PID estimates no disturbance (it logs f̂ = 0): no estimation error.
    m.fhat_error_rms = run.config.controller.type == ControllerOptions::Type::kPid
                           ? std::numeric_limits<double>::quiet_NaN()
                           : RmsDifferenceFrom(f_hat, f, t, run.steady_start, Ts);
    m.rate_rms = RateRms(tau, Ts);
    m.noise_gain = NoiseGain(p_hat, p, t, run.steady_start, Ts, run.config.noise.std[i]);
    m.peak_tau_1s = PeakAbsUntil(tau, t, 1.0, Ts);
    // A run that stopped early has no (complete) steady window.
    if (!status.stable) {
      constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
      m.max_steady_error = m.fhat_error_rms = m.noise_gain = kNan;
    }
  }
  return out;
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
      lane = batch_detail::MakeLane(runs[i].config);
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
