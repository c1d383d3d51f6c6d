// SPMD scale-out of the robust cost (equations.md §11, "Scale-out"): when
// several processes evaluate one candidate together, each simulates one
// contiguous block of the scenario set and an exchange fills every other
// slot from the process that simulated it. Every process then holds the
// same per-scenario results in scenario order and takes the same aggregate,
// bit for bit, whatever the number of processes. analysis/ knows no
// transport: the exchange is implemented elsewhere (mpi/).
#pragma once

#include <span>
#include <utility>

#include "core/sim/cost.h"

namespace usvtune {

// Scenarios [first, second) of n for part `index` of `parts` (≥ 1): the
// first n mod parts parts take one more. Empty when parts > n for the
// extra parts.
std::pair<int, int> ContiguousBlock(int n, int parts, int index);

class ScenarioPartition {
 public:
  virtual ~ScenarioPartition() = default;
  // The block of the n scenarios this process simulates.
  virtual std::pair<int, int> Block(int n) const = 0;
  // On entry, this process's block of `all` is filled; on return every slot
  // is, identically on every process. A collective: every process calls it
  // for every evaluation, in the same order.
  virtual void Exchange(std::span<CostBreakdown> all) const = 0;
};

}  // namespace usvtune
