// The process group of a build with USVTUNE_WITH_MPI: the ranks of the MPI
// job when a launcher started this process, else this process alone (as
// process_group_single.cc).
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <streambuf>

#include "apps/process_group.h"
#include "apps/stop_signals.h"
#include "mpi/mpi_job.h"
#include "mpi/mpi_scenario_partition.h"
#include "mpi/stop_agreement.h"

namespace usvtune::cli {
namespace {

class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
};

struct Group {
  std::optional<MpiJob> job;
  std::optional<MpiScenarioPartition> partition;
  std::atomic<bool> agreed_stop{false};
  int agreed_signal = 0;
  NullBuffer null;
  std::streambuf* old_out = nullptr;
  std::streambuf* old_err = nullptr;
};
Group g_group;

}  // namespace

ProcessGroupScope::ProcessGroupScope(int* argc, char*** argv) {
  if (!MpiJob::Launched()) return;
  g_group.job.emplace(argc, argv);
  g_group.partition.emplace(*g_group.job);
  if (g_group.job->rank() != 0) {
    g_group.old_out = std::cout.rdbuf(&g_group.null);
    g_group.old_err = std::cerr.rdbuf(&g_group.null);
  }
}

ProcessGroupScope::~ProcessGroupScope() {
  if (g_group.old_out) std::cout.rdbuf(g_group.old_out);
  if (g_group.old_err) std::cerr.rdbuf(g_group.old_err);
  g_group.partition.reset();
  g_group.job.reset();
}

namespace processes {

int Rank() { return g_group.job ? g_group.job->rank() : 0; }
int Size() { return g_group.job ? g_group.job->size() : 1; }

const ScenarioPartition* Partition() { return g_group.partition ? &*g_group.partition : nullptr; }

const std::atomic<bool>* StopFlag() {
  return g_group.job ? &g_group.agreed_stop : &StopSignals::stop_flag();
}

std::function<void(StopDecision&)> StopAgreement() {
  if (!g_group.job) return {};
  return [](StopDecision& d) {
    const int signal = StopSignals::stop_requested() ? StopSignals::signal_number() : 0;
    const int agreed = AgreeStop(*g_group.job, signal, d);
    if (agreed != 0 && g_group.agreed_signal == 0) {
      g_group.agreed_signal = agreed;
      g_group.agreed_stop.store(true);
    }
  };
}

int StopExitCode() { return g_group.job ? 128 + g_group.agreed_signal : StopSignals::exit_code(); }

const char* StopSignalName() {
  return g_group.job ? StopSignals::name_of(g_group.agreed_signal) : StopSignals::signal_name();
}

bool AbortAll(int code, const std::string& message) {
  if (!g_group.job) return false;
  g_group.job->Abort(code, message);
}

bool AllOk(bool ok, const std::string& error, int code) {
  if (!g_group.job) return ok;
  int mine = ok ? 0 : 1, failed = 0;
  MPI_Allreduce(&mine, &failed, 1, MPI_INT, MPI_SUM, g_group.job->comm());
  if (failed == 0) return true;
  if (failed == g_group.job->size()) return false;  // everywhere: rank 0 says why
  if (!ok) g_group.job->Abort(code, error);
  // The failing ranks abort the job; wait for it rather than go on alone.
  MPI_Barrier(g_group.job->comm());
  g_group.job->Abort(code, "another rank failed");
}

std::vector<char> GatherBytes(std::span<const char> mine) {
  if (!g_group.job) return {mine.begin(), mine.end()};
  return g_group.job->GatherToRoot(mine);
}

int AgreeSignal() {
  const int mine = StopSignals::signal_number();
  if (!g_group.job) return mine;
  int agreed = 0;
  MPI_Allreduce(&mine, &agreed, 1, MPI_INT, MPI_MAX, g_group.job->comm());
  return agreed;
}

std::string TrafficReport() {
  if (!g_group.partition) return "";
  const MpiScenarioPartition::Traffic& t = g_group.partition->traffic();
  std::ostringstream line;
  line << "mpi: " << Size() << " ranks, " << t.exchanges << " exchanges";
  if (t.exchanges > 0)
    line << ", " << t.bytes / t.exchanges << " bytes and " << 1e6 * t.seconds / t.exchanges
         << " us per exchange (rank 0, waiting included)";
  return line.str();
}

}  // namespace processes
}  // namespace usvtune::cli
