// The process group of a build without MPI: this process alone.
#include "apps/process_group.h"
#include "apps/stop_signals.h"

namespace usvtune::cli {

ProcessGroupScope::ProcessGroupScope(int*, char***) {}
ProcessGroupScope::~ProcessGroupScope() = default;

namespace processes {

int Rank() { return 0; }
int Size() { return 1; }
const ScenarioPartition* Partition() { return nullptr; }
const std::atomic<bool>* StopFlag() { return &StopSignals::stop_flag(); }
std::function<void(StopDecision&)> StopAgreement() { return {}; }
int StopExitCode() { return StopSignals::exit_code(); }
const char* StopSignalName() { return StopSignals::signal_name(); }
bool AbortAll(int, const std::string&) { return false; }
bool AllOk(bool ok, const std::string&, int) { return ok; }
std::vector<char> GatherBytes(std::span<const char> mine) { return {mine.begin(), mine.end()}; }
int AgreeSignal() { return StopSignals::signal_number(); }
std::string TrafficReport() { return ""; }

}  // namespace processes
}  // namespace usvtune::cli
