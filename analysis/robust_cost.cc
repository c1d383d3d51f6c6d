#include "analysis/robust_cost.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <thread>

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

RobustCost EvaluateRobustCost(const std::vector<Scenario>& scenarios, const CostOptions& cost,
                              const RobustCostOptions& options) {
  RobustCost out;
  const int n = static_cast<int>(scenarios.size());
  out.scenarios.resize(n);
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(n, 1));
  // Scenario s goes to worker s mod threads; each writes only its slots.
  auto work = [&](int w) {
    for (int s = w; s < n; s += threads) out.scenarios[s] = EvaluateCost(scenarios[s], cost);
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
  std::vector<double> totals;
  totals.reserve(n);
  for (const CostBreakdown& b : out.scenarios) totals.push_back(b.total);
  out.value = AggregateCosts(std::move(totals), options);
  return out;
}

}  // namespace usvtune
