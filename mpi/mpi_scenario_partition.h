// The ScenarioPartition of an MPI job (analysis/scenario_partition.h): rank r
// simulates ContiguousBlock(n, size, r), and the blocks are exchanged with
// MPI_Allgatherv in rank order, which is scenario order, so every rank
// holds the same costs in the same slots.
#pragma once

#include <chrono>

#include "analysis/scenario_partition.h"
#include "mpi/mpi_job.h"

namespace usvtune {

class MpiScenarioPartition final : public ScenarioPartition {
 public:
  explicit MpiScenarioPartition(const MpiJob& job) : job_(&job) {}

  std::pair<int, int> Block(int n) const override;
  void Exchange(std::span<CostBreakdown> all) const override;

  // What the exchanges cost so far, for the scaling figures
  // (benchmarks/RESULTS.md): their number, the bytes every rank received
  // in total, and the wall time spent in them (waiting for the slowest
  // rank included).
  struct Traffic {
    long exchanges = 0;
    long long bytes = 0;
    double seconds = 0.0;
  };
  const Traffic& traffic() const { return traffic_; }

 private:
  const MpiJob* job_;
  mutable Traffic traffic_;
};

}  // namespace usvtune
