#include "analysis/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "core/sim/batch_simulator.h"
#include "core/sim/lanes.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A closed loop's actuator limits (equations.md §6.4, §14); open loop has none.
ActuatorLimits Limits(const Scenario& s) {
  if (s.controller.type == ControllerOptions::Type::kOpenLoop) return {};
  return s.controller.Limits();
}

// MetricsAccumulator plus the figures it does not keep.
class CampaignSink {
 public:
  CampaignSink(const Scenario& s, double steady_start)
      : metrics_(s.sim.Ts, s.sim.steps(), steady_start), limits_(Limits(s)), Ts_(s.sim.Ts) {}

  void operator()(const StepSample& smp) {
    metrics_(smp);
    ++samples_;
    for (int i = 0; i < 3; ++i) {
      max_e_[i] = std::max(max_e_[i], std::abs(smp.ref.r[i] - smp.x[i]));
      peak_tau_[i] = std::max(peak_tau_[i], std::abs(smp.tau_b[i]));
    }
    saturated_ += AtLimit(smp.tau_b);
    tau_prev_ = smp.tau_b;
  }

  MonteCarloRun Finish(const RunStatus& status, const Eigen::Vector3d& error_bound) const {
    MonteCarloRun r;
    r.status = status;
    r.summary = metrics_.Finish(status);
    r.max_error = max_e_;
    r.peak_tau = peak_tau_;
    r.saturated_fraction = samples_ ? static_cast<double>(saturated_) / samples_ : 0.0;
    // Over the steady window: the whole run's max |e| is often the initial
    // offset, the same for every draw.
    for (int i = 0; i < 3; ++i)
      r.severity = std::max(r.severity, r.summary.channel[i].max_steady_error / error_bound[i]);
    return r;
  }

 private:
  // At the magnitude limit, or stepped by the full rate from τ_k−1: the
  // mapper clamps to exactly these values, the margin absorbs rounding.
  bool AtLimit(const Eigen::Vector3d& tau) const {
    constexpr double kMargin = 1.0 - 1e-12;
    bool at = false;
    for (int i = 0; i < 3; ++i) {
      if (limits_.tau_max) at |= std::abs(tau[i]) >= (*limits_.tau_max)[i] * kMargin;
      if (limits_.tau_rate_max)
        at |= std::abs(tau[i] - tau_prev_[i]) >= (*limits_.tau_rate_max)[i] * Ts_ * kMargin;
    }
    return at;
  }

  MetricsAccumulator metrics_;
  ActuatorLimits limits_;
  double Ts_;
  Eigen::Vector3d tau_prev_ = Eigen::Vector3d::Zero();  // τ_−1 = 0
  std::array<double, 3> max_e_{}, peak_tau_{};
  long samples_ = 0, saturated_ = 0;
};

MetricPercentiles Percentiles(const MonteCarloMetric& m, std::span<const MonteCarloRun> runs) {
  std::vector<double> x;
  for (const MonteCarloRun& r : runs)
    if (r.status.stable) x.push_back(m.value(r, m.channel));
  MetricPercentiles p{m.name, m.channel, kNaN, kNaN, kNaN, kNaN};
  if (x.empty()) return p;
  std::sort(x.begin(), x.end());
  p.p50 = Percentile(x, 0.50);
  p.p95 = Percentile(x, 0.95);
  p.p99 = Percentile(x, 0.99);
  p.max = x.back();
  return p;
}

long WorstRun(std::span<const MonteCarloRun> runs) {
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!runs[i].status.stable) return static_cast<long>(i);
  long worst = 0;
  for (std::size_t i = 1; i < runs.size(); ++i)
    if (runs[i].severity > runs[worst].severity) worst = static_cast<long>(i);
  return worst;
}

// Runs [begin, end) (at most kDefaultLanes) of `scenarios` into runs[begin …]:
// together in one BatchSimulator when they can share it (issue 12 point 2;
// each lane gives its scalar run's numbers, core/sim/batch_simulator.h), else
// one by one, which also reports a scenario the simulator refuses. Each
// lane's samples go, while it is active, to its own CampaignSink, so a run's
// figures do not depend on its lane companions.
void RunGroup(std::span<const Scenario> scenarios, std::size_t begin, std::size_t end,
              double steady_start, std::vector<MonteCarloRun>* runs) {
  constexpr int K = kDefaultLanes;
  std::vector<const Scenario*> group;
  for (std::size_t i = begin; i < end; ++i) group.push_back(&scenarios[i]);
  std::optional<BatchSimulator<K>> sim;
  if (group.size() > 1) {
    try {
      sim.emplace(group);
    } catch (const std::exception&) {
      // Not batchable together (or one of them not at all): the scalar path.
    }
  }
  if (!sim) {
    for (std::size_t i = begin; i < end; ++i)
      (*runs)[i] = RunMonteCarloCase(scenarios[i], steady_start);
    return;
  }
  std::vector<CampaignSink> sinks;
  sinks.reserve(group.size());
  for (const Scenario* s : group) sinks.emplace_back(*s, steady_start);
  StepSample one;
  const std::array<RunStatus, K> status = sim->Run([&](const BatchSample<K>& b) {
    for (std::size_t l = 0; l < sinks.size(); ++l) {
      if (!b.active[static_cast<int>(l)]) continue;
      LaneSample(b, static_cast<int>(l), &one);
      sinks[l](one);
    }
  });
  for (std::size_t l = 0; l < group.size(); ++l)
    (*runs)[begin + l] = sinks[l].Finish(status[l], group[l]->sim.error_bound);
}

}  // namespace

MonteCarloRun RunMonteCarloCase(const Scenario& scenario, double steady_start) {
  const Simulator sim(scenario);
  CampaignSink sink(scenario, steady_start);
  const RunStatus status = sim.Run(sink);
  return sink.Finish(status, scenario.sim.error_bound);
}

std::vector<MonteCarloRun> RunMonteCarlo(std::span<const Scenario> scenarios,
                                         const MonteCarloOptions& options) {
  std::vector<MonteCarloRun> runs(scenarios.size());
  // Work item i: runs [i K, (i + 1) K), the lanes of one batch.
  constexpr std::size_t K = kDefaultLanes;
  const std::size_t items = (scenarios.size() + K - 1) / K;
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max<int>(1, static_cast<int>(items)));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto worker = [&] {
    const auto stopped = [&] { return options.stop && options.stop->load(); };
    for (std::size_t i; !failed.load() && !stopped() && (i = next.fetch_add(1)) < items;) {
      try {
        RunGroup(scenarios, i * K, std::min(runs.size(), (i + 1) * K), options.steady_start, &runs);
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
  return runs;
}

const std::vector<MonteCarloMetric>& MonteCarloMetrics() {
  static const std::vector<MonteCarloMetric> metrics = [] {
    std::vector<MonteCarloMetric> m;
    for (int c = 0; c < 3; ++c)
      m.push_back({"max_error", c, [](const MonteCarloRun& r, int i) { return r.max_error[i]; }});
    for (int c = 0; c < 3; ++c)
      m.push_back({"max_steady_error", c, [](const MonteCarloRun& r, int i) {
                     return r.summary.channel[i].max_steady_error;
                   }});
    for (int c = 0; c < 3; ++c)
      m.push_back({"rms_error", c,
                   [](const MonteCarloRun& r, int i) { return r.summary.channel[i].rms_error; }});
    for (int c = 0; c < 3; ++c)
      m.push_back({"peak_tau", c, [](const MonteCarloRun& r, int i) { return r.peak_tau[i]; }});
    m.push_back({"saturated_fraction", -1,
                 [](const MonteCarloRun& r, int) { return r.saturated_fraction; }});
    return m;
  }();
  return metrics;
}

MonteCarloSummary SummarizeMonteCarlo(std::span<const MonteCarloRun> runs) {
  if (runs.empty()) throw std::invalid_argument("Monte Carlo summary: no runs");
  MonteCarloSummary s;
  long stable = 0;
  for (const MonteCarloRun& r : runs) stable += r.status.stable;
  s.stable = WilsonInterval(stable, static_cast<long>(runs.size()));
  s.unstable = static_cast<long>(runs.size()) - stable;
  s.worst = WorstRun(runs);
  for (const MonteCarloMetric& m : MonteCarloMetrics()) s.metrics.push_back(Percentiles(m, runs));
  return s;
}

}  // namespace usvtune
