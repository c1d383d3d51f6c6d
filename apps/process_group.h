// The processes that run one command together: this one alone, or, in a
// build with USVTUNE_WITH_MPI started by mpirun/srun, every rank of the MPI
// job (SPMD, docs/equations.md "Scale-out"). The commands ask it what to
// share and who writes; only process_group_mpi.cc knows MPI, and a build
// without it links process_group_single.cc instead.
#pragma once

#include <atomic>
#include <cstring>
#include <functional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "analysis/scenario_partition.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune::cli {

// For main's lifetime: joins the MPI job when launched in one, and makes
// every rank but 0 quiet (std::cout and std::cerr discard), so that the
// job prints what one process would.
class ProcessGroupScope {
 public:
  ProcessGroupScope(int* argc, char*** argv);
  ~ProcessGroupScope();
  ProcessGroupScope(const ProcessGroupScope&) = delete;
  ProcessGroupScope& operator=(const ProcessGroupScope&) = delete;
};

namespace processes {

int Rank();
int Size();
// Rank 0 (or the only process): the one that writes outputs and prints.
inline bool IsRoot() { return Rank() == 0; }
// For RobustCostOptions::partition; null for a process alone.
const ScenarioPartition* Partition();
// The flag the search polls (TuneVariantsOptions::stop): StopSignals' own
// for a process alone, else the one every rank agreed on at the last
// evaluation.
const std::atomic<bool>* StopFlag();
// TunerOptions::agree_stop: null for a process alone.
std::function<void(StopDecision&)> StopAgreement();
// 128 + the (agreed) signal, and its name, as StopSignals::exit_code() and
// signal_name().
int StopExitCode();
const char* StopSignalName();
// Ends every process with `code` after a failure on this one, `message`
// on stderr (even on a quiet rank). For a process alone: returns false and
// does nothing (the caller returns its code as before).
bool AbortAll(int code, const std::string& message);
// A collective: whether every process has `ok`. When some but not all
// have it, the failing ones print `error` (named by rank) and the job ends
// with `code`: the others would otherwise wait for them forever.
bool AllOk(bool ok, const std::string& error, int code);
// A collective: every process's `mine` to rank 0, concatenated in rank
// order there (empty elsewhere). For a process alone: `mine`.
std::vector<char> GatherBytes(std::span<const char> mine);
// The runs [first, end) of n this process computes for a command that
// splits independent runs (verify, bench) in contiguous blocks.
inline std::pair<int, int> RunBlock(int n) { return ContiguousBlock(n, Size(), Rank()); }
// Each process's block of runs, gathered to rank 0 in run order. The items
// go as their bytes: the ranks of one job run the same binary.
template <class T>
std::vector<T> GatherRuns(std::span<const T> mine) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::vector<char> bytes =
      GatherBytes({reinterpret_cast<const char*>(mine.data()), mine.size() * sizeof(T)});
  std::vector<T> all(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(all.data(), bytes.data(), bytes.size());
  return all;
}
// A collective after work that polls StopSignals alone (verify, bench): the
// signal any process received (0 if none), so that all of them stop
// together. For a process alone: StopSignals' own.
int AgreeSignal();

// What the exchanges cost so far, for a process group that exchanges:
// "" for a process alone, else one line for stderr.
std::string TrafficReport();

}  // namespace processes
}  // namespace usvtune::cli
