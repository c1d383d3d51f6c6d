// Global-then-local search over a box (equations.md §12): a global NLopt algorithm
// for its budget of evaluations, then a local derivative-free polish from
// the best point found. The tuner sees only a cost function of the
// decision vector, never a scenario or a file.
//
// The objective wrapper keeps the best point so far itself, so a stop
// (SIGINT through `stop`, the time limit, NLopt's roundoff_limited, an
// exception) still returns the best point evaluated.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace usvtune {

using CostFunction = std::function<double(const std::vector<double>&)>;

struct TuneProgress {
  const char* phase = "";  // "start", "global" or "local"
  long evaluations = 0;    // so far, both phases
  long budget = 0;         // global + local evaluations
  double best_cost = 0.0;
  double elapsed_s = 0.0;
};

// Whether the search stops before the next evaluation: a stop request (the
// flag) or the time limit.
struct StopDecision {
  bool interrupted = false;
  bool timed_out = false;
};

struct TunerOptions {
  std::string global_algorithm = "GN_DIRECT_L";
  int global_evaluations = 300;  // budget of the global phase; 0 skips it
  // Local optimizer inside G_MLSL / GN_MLSL(_LDS) (ignored otherwise).
  std::string mlsl_local_algorithm = "LN_BOBYQA";
  std::string local_algorithm = "LN_BOBYQA";
  int local_evaluations = 100;   // budget of the polish; 0 skips it
  double local_xtol_rel = 1e-4;  // relative x tolerance of the polish (log10 units)
  std::uint64_t seed = 1;        // nlopt::srand, for the stochastic algorithms
  double max_time_s = 0.0;       // wall-clock limit over both phases; 0: none
  // Set (e.g. by a SIGINT handler) to stop at the next evaluation.
  const std::atomic<bool>* stop = nullptr;
  // Called after each evaluation; the callee rate-limits its output.
  std::function<void(const TuneProgress&)> progress;
  // Processes that run the same search together (SPMD, mpi/) must stop at
  // the same evaluation: when set, every stop check hands this process's
  // own decision to it, to be replaced by the one all of them agree on (a
  // collective, called the same number of times on every process). Null:
  // the process decides alone.
  std::function<void(StopDecision&)> agree_stop;

  bool IsValid(std::string* error) const;
};

struct TuneSummary {
  enum class Status { kConverged, kBudget, kInterrupted, kTimeLimit, kFailure };
  Status status = Status::kFailure;
  std::string message;
  std::vector<double> x;  // best point evaluated
  double cost = 0.0;      // its cost
  long evaluations = 0;
  long global_evaluations = 0;
  long local_evaluations = 0;
  int global_result = 0;  // nlopt::result codes (0: phase not run)
  int local_result = 0;
  double wall_time_s = 0.0;
  // (evaluation index, best cost so far) at each improvement, the start
  // (index 1) first: the convergence curve. The evaluations run one after
  // another, so the same cost and seed give the same history.
  std::vector<std::pair<long, double>> history;

  bool interrupted() const { return status == Status::kInterrupted; }
  std::string BriefReport() const;
};
const char* TuneStatusName(TuneSummary::Status s);

// Minimizes `cost` over lower ≤ x ≤ upper, starting the count with x0
// (evaluated first, so the result is never worse than x0). Throws
// std::invalid_argument for invalid options or bounds; never for a cost
// value.
TuneSummary Tune(const CostFunction& cost, const std::vector<double>& lower,
                 const std::vector<double>& upper, const std::vector<double>& x0,
                 const TunerOptions& options);

}  // namespace usvtune
