#include "mpi/mpi_job.h"

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace usvtune {

bool MpiJob::Launched() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

MpiJob::MpiJob(int* argc, char*** argv) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiJob::~MpiJob() { MPI_Finalize(); }

std::vector<char> MpiJob::GatherToRoot(std::span<const char> mine) const {
  if (mine.size() > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("MpiJob::GatherToRoot: a block of more than 2 GB");
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(rank_ == 0 ? size_ : 0), offsets(counts.size());
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm());
  long long total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = static_cast<int>(total);
    total += counts[r];
  }
  // Checked on rank 0 only, before the bytes move: the others would then
  // wait in MPI_Gatherv, so it aborts the job rather than throw.
  if (total > INT_MAX) Abort(1, "MpiJob::GatherToRoot: more than 2 GB to gather");
  std::vector<char> all(static_cast<std::size_t>(total));
  MPI_Gatherv(mine.data(), count, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
              comm());
  return all;
}

void MpiJob::Abort(int code, const std::string& message) const {
  std::fprintf(stderr, "usvtune: rank %d of %d: %s\n", rank_, size_, message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; if it did, still end here
}

}  // namespace usvtune
