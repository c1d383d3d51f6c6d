#include "mpi/mpi_scenario_partition.h"

#include <climits>
#include <stdexcept>
#include <vector>

#include "mpi/cost_breakdown_codec.h"

namespace usvtune {

std::pair<int, int> MpiScenarioPartition::Block(int n) const {
  return ContiguousBlock(n, job_->size(), job_->rank());
}

void MpiScenarioPartition::Exchange(std::span<CostBreakdown> all) const {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(all.size()), size = job_->size();
  const auto [first, end] = Block(n);
  std::vector<char> mine;
  EncodeCostBreakdowns(all.subspan(first, end - first), &mine);
  if (mine.size() > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("MpiScenarioPartition: a block of more than 2 GB of costs");
  // The messages make the blocks' sizes differ: those first, then the bytes.
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(size), offsets(size);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, job_->comm());
  long long total = 0;
  for (int r = 0; r < size; ++r) {
    offsets[r] = static_cast<int>(total);
    total += counts[r];
  }
  if (total > INT_MAX)
    throw std::runtime_error("MpiScenarioPartition: more than 2 GB of costs per evaluation");
  std::vector<char> bytes(static_cast<std::size_t>(total));
  MPI_Allgatherv(mine.data(), count, MPI_CHAR, bytes.data(), counts.data(), offsets.data(),
                 MPI_CHAR, job_->comm());
  // Rank r's block is scenarios ContiguousBlock(n, size, r): in rank order,
  // the bytes are in scenario order. Decoding this rank's own block again
  // gives back the same values.
  DecodeCostBreakdowns(bytes, all);
  ++traffic_.exchanges;
  traffic_.bytes += total + static_cast<long long>(size) * sizeof(int);
  traffic_.seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace usvtune
