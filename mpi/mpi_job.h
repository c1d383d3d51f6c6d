// The MPI job this process is one rank of (SPMD: every rank runs the same
// command, docs/equations.md "Scale-out"). Initialized only when a launcher
// (mpirun, srun) started the process, so that the same binary run alone
// behaves as a build without MPI.
#pragma once

#include <mpi.h>

#include <span>
#include <string>
#include <vector>

namespace usvtune {

class MpiJob {
 public:
  // Whether the environment names an MPI launcher (Open MPI's, PMIx's or
  // PMI's rank variable).
  static bool Launched();

  // MPI_Init_thread (funneled: only the main thread calls MPI; the
  // scenario threads do not). Throws std::runtime_error when it fails.
  MpiJob(int* argc, char*** argv);
  ~MpiJob();  // MPI_Finalize
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return MPI_COMM_WORLD; }

  // A collective: every rank's bytes to rank 0, concatenated in rank order
  // there (MPI_Gatherv); empty on the other ranks.
  std::vector<char> GatherToRoot(std::span<const char> mine) const;

  // Writes "usvtune: rank R: <message>" to stderr, unbuffered, and ends
  // every rank of the job with exit status `code` (MPI_Abort).
  [[noreturn]] void Abort(int code, const std::string& message) const;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace usvtune
