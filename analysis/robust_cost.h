// Robust cost over a scenario set (equations.md §11): the scenarios (plant
// scalings, disturbance and noise seeds) are evaluated independently, in
// parallel on `threads` std::threads, each into its own slot; the
// aggregate is then taken in scenario order. So the result is
// bit-identical for any thread count. Batched (the default), scenarios
// s = g K … g K + K − 1 form lane group g, and the threads take the groups
// as they took the scenarios; the ones the pre-checks reject (cost.h) leave
// their lane empty, and a group whose scenarios cannot share a batch
// (BatchSimulator::Incompatible) runs them one by one.
//
//   mean:  (1/n) Σ J_s
//   max:   max_s J_s
//   cvar:  CVaR_α, the mean of the ⌈(1 − α) n⌉ largest J_s (α = 0: the mean;
//          α → 1: the max)
#pragma once

#include <string>
#include <vector>

#include "analysis/scenario_partition.h"
#include "core/sim/cost.h"
#include "core/sim/scenario.h"

namespace usvtune {

enum class Aggregate { kMean, kMax, kCvar };
const char* AggregateName(Aggregate a);

struct RobustCostOptions {
  Aggregate aggregate = Aggregate::kMean;
  double cvar_alpha = 0.8;  // CVaR level α ∈ [0, 1)
  int threads = 0;          // 0: std::thread::hardware_concurrency()
  // Simulate the scenarios kDefaultLanes at a time in the lanes of a
  // BatchSimulator (core/sim/batch_simulator.h): the same costs, to 1e-12
  // relative (the same bits with the same compiler flags). False: one
  // scalar Simulator per scenario, the reference path. Not a config field.
  bool batched = true;
  // Several processes sharing each evaluation (analysis/scenario_partition.h):
  // this one simulates only its block, the partition's exchange fills the
  // rest. Null: this process simulates every scenario. Not a config field.
  const ScenarioPartition* partition = nullptr;

  bool IsValid(std::string* error) const;
};

struct RobustCost {
  double value = 0.0;                    // the aggregate
  std::vector<CostBreakdown> scenarios;  // in scenario order
  bool all_stable() const;
};

double AggregateCosts(std::vector<double> costs, const RobustCostOptions& options);

// Never throws for a bad candidate (each EvaluateCost does not).
RobustCost EvaluateRobustCost(const std::vector<Scenario>& scenarios, const CostOptions& cost,
                              const RobustCostOptions& options);

}  // namespace usvtune
