#include "analysis/robust_cost.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <functional>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "core/sim/batch_cost.h"
#include "core/sim/batch_simulator.h"

namespace usvtune {

const char* AggregateName(Aggregate a) {
  switch (a) {
    case Aggregate::kMean:
      return "mean";
    case Aggregate::kMax:
      return "max";
    case Aggregate::kCvar:
      return "cvar";
  }
  return "?";
}

bool RobustCostOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(cvar_alpha >= 0.0 && cvar_alpha < 1.0))
    why << "cvar_alpha = " << cvar_alpha << " must be in [0, 1)";
  else if (threads < 0)
    why << "threads = " << threads << " must be >= 0";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

bool RobustCost::all_stable() const {
  return std::all_of(scenarios.begin(), scenarios.end(),
                     [](const CostBreakdown& b) { return b.status == CostStatus::kStable; });
}

double AggregateCosts(std::vector<double> costs, const RobustCostOptions& options) {
  if (costs.empty()) return 0.0;
  switch (options.aggregate) {
    case Aggregate::kMean: {
      double s = 0.0;
      for (double c : costs) s += c;  // fixed order
      return s / static_cast<double>(costs.size());
    }
    case Aggregate::kMax:
      return *std::max_element(costs.begin(), costs.end());
    case Aggregate::kCvar: {
      const auto n = costs.size();
      const auto tail = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil((1.0 - options.cvar_alpha) * n - 1e-12)));
      std::sort(costs.begin(), costs.end(), std::greater<double>());
      double s = 0.0;
      for (std::size_t i = 0; i < tail; ++i) s += costs[i];
      return s / static_cast<double>(tail);
    }
  }
  return 0.0;
}

namespace {

// EvaluateCost of scenarios [begin, end) (at most kDefaultLanes), into
// (*out)[begin …]: the pre-checks one by one, the runs they pass together
// in one BatchSimulator, or one by one when those cannot share a batch.
void EvaluateGroup(const std::vector<Scenario>& scenarios, int begin, int end,
                   const CostOptions& cost, std::vector<CostBreakdown>* out) {
  constexpr int K = kDefaultLanes;
  std::vector<const Scenario*> run;
  std::vector<int> slot;
  for (int s = begin; s < end; ++s) {
    if (!PrecheckCost(scenarios[s], cost, &(*out)[s])) continue;
    run.push_back(&scenarios[s]);
    slot.push_back(s);
  }
  if (run.empty()) return;
  std::optional<BatchSimulator<K>> sim;
  try {
    sim.emplace(run);
  } catch (const std::exception&) {
    // Not batchable together (or one of them not at all): the scalar path,
    // which also reports a scenario the simulator refuses.
    for (int s : slot) (*out)[s] = EvaluateCost(scenarios[s], cost);
    return;
  }
  std::array<Eigen::Vector3d, K> scale;
  for (int l = 0; l < K; ++l) scale[l] = EffortScale(*run[std::min<int>(l, run.size() - 1)]);
  const SimOptions& so = run[0]->sim;
  BatchCostAccumulator<K> acc(cost, so.Ts, so.steps(), scale);
  const std::array<RunStatus, K> status = sim->Run(acc);
  for (std::size_t l = 0; l < run.size(); ++l)
    FinishCost(*run[l], cost, status[l], acc.error(l), acc.effort(l), acc.rate(l),
               &(*out)[slot[l]]);
}

}  // namespace

RobustCost EvaluateRobustCost(const std::vector<Scenario>& scenarios, const CostOptions& cost,
                              const RobustCostOptions& options) {
  RobustCost out;
  const int n = static_cast<int>(scenarios.size());
  out.scenarios.resize(n);
  // This process's block [first, end): all of them unless partitioned.
  const auto [first, end] = options.partition ? options.partition->Block(n) : std::pair{0, n};
  const int mine = end - first;
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  // Work item i: scenario first + i, or lane group i of the block when
  // batched (a scenario's cost does not depend on its lane companions,
  // batch_simulator.h, so neither on where the block starts).
  constexpr int kLanes = kDefaultLanes;
  const int items = options.batched ? (mine + kLanes - 1) / kLanes : mine;
  threads = std::clamp(threads, 1, std::max(items, 1));
  // Item i goes to worker i mod threads; each writes only its slots.
  auto work = [&](int w) {
    for (int i = w; i < items; i += threads) {
      if (options.batched) {
        EvaluateGroup(scenarios, first + i * kLanes, std::min(end, first + (i + 1) * kLanes), cost,
                      &out.scenarios);
      } else {
        out.scenarios[first + i] = EvaluateCost(scenarios[first + i], cost);
      }
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& t : pool) t.join();
  }
  if (options.partition) options.partition->Exchange(out.scenarios);
  std::vector<double> totals;
  totals.reserve(n);
  for (const CostBreakdown& b : out.scenarios) totals.push_back(b.total);
  out.value = AggregateCosts(std::move(totals), options);
  return out;
}

}  // namespace usvtune
