#include "optimizers/tuning/tuner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

#include "optimizers/tuning/nlopt_algorithms.h"

namespace usvtune {
namespace {

using Clock = std::chrono::steady_clock;

// What NLopt calls: counts, keeps the best point, honours the stop flag
// and the time limit by force_stop (the C++ API then throws
// nlopt::forced_stop, which Tune catches).
struct Objective {
  const CostFunction* cost = nullptr;
  const TunerOptions* options = nullptr;
  Clock::time_point start;
  nlopt::opt* current = nullptr;
  const char* phase = "start";
  long evaluations = 0, budget = 0;
  std::vector<double> best_x;
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::pair<long, double>> history;
  bool interrupted = false, timed_out = false;

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }

  bool ShouldStop() {
    StopDecision d;
    d.interrupted = options->stop && options->stop->load(std::memory_order_relaxed);
    d.timed_out = options->max_time_s > 0.0 && elapsed() >= options->max_time_s;
    if (options->agree_stop) options->agree_stop(d);
    interrupted = interrupted || d.interrupted;
    timed_out = timed_out || d.timed_out;
    return interrupted || timed_out;
  }

  double operator()(const std::vector<double>& x) {
    // The first point is always evaluated, so that there is a best point.
    if (evaluations > 0 && ShouldStop()) {
      if (current) current->force_stop();
      return best;  // not a new point: the search is over
    }
    double f = (*cost)(x);
    // NLopt has no use for NaN/Inf; the cost should never give them.
    if (!std::isfinite(f)) f = 1e300;
    ++evaluations;
    if (f < best) {
      best = f;
      best_x = x;
      history.emplace_back(evaluations, f);
    }
    if (options->progress) options->progress({phase, evaluations, budget, best, elapsed()});
    return f;
  }

  static double Call(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
    return (*static_cast<Objective*>(data))(x);
  }
};

// Runs one phase; returns the nlopt result code. roundoff_limited and
// forced_stop keep the point the wrapper tracked.
int RunPhase(nlopt::opt& opt, Objective& obj, const std::vector<double>& start,
             std::string* message) {
  obj.current = &opt;
  std::vector<double> x = start;
  double f = 0.0;
  int code = 0;
  try {
    code = static_cast<int>(opt.optimize(x, f));
  } catch (const nlopt::roundoff_limited&) {
    code = static_cast<int>(nlopt::ROUNDOFF_LIMITED);
  } catch (const nlopt::forced_stop&) {
    code = static_cast<int>(nlopt::FORCED_STOP);
  } catch (const std::exception& e) {
    code = static_cast<int>(nlopt::FAILURE);
    if (message) *message = e.what();
  }
  obj.current = nullptr;
  return code;
}

}  // namespace

const char* TuneStatusName(TuneSummary::Status s) {
  switch (s) {
    case TuneSummary::Status::kConverged:
      return "converged";
    case TuneSummary::Status::kBudget:
      return "budget";
    case TuneSummary::Status::kInterrupted:
      return "interrupted";
    case TuneSummary::Status::kTimeLimit:
      return "time_limit";
    case TuneSummary::Status::kFailure:
      return "failure";
  }
  return "?";
}

bool TunerOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (global_evaluations > 0 && !FindGlobalAlgorithm(global_algorithm))
    why << "global_algorithm \"" << global_algorithm << "\" is not one of "
        << GlobalAlgorithmNames();
  else if (global_evaluations > 0 && FindGlobalAlgorithm(global_algorithm)->needs_local &&
           !FindLocalAlgorithm(mlsl_local_algorithm))
    why << "mlsl_local_algorithm \"" << mlsl_local_algorithm << "\" is not one of "
        << LocalAlgorithmNames();
  else if (local_evaluations > 0 && !FindLocalAlgorithm(local_algorithm))
    why << "local_algorithm \"" << local_algorithm << "\" is not one of " << LocalAlgorithmNames();
  else if (global_evaluations < 0 || local_evaluations < 0)
    why << "evaluation budgets (" << global_evaluations << ", " << local_evaluations
        << ") must be >= 0";
  else if (!(max_time_s >= 0.0))
    why << "max_time_s = " << max_time_s << " must be >= 0";
  else if (!(local_xtol_rel > 0.0))
    why << "local_xtol_rel = " << local_xtol_rel << " must be > 0";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

std::string TuneSummary::BriefReport() const {
  std::ostringstream s;
  s << TuneStatusName(status) << ": cost " << cost << " after " << evaluations
    << " evaluations (global " << global_evaluations << ", local " << local_evaluations << ") in "
    << wall_time_s << " s; nlopt results " << global_result << ", " << local_result;
  if (!message.empty()) s << "; " << message;
  return s.str();
}

TuneSummary Tune(const CostFunction& cost, const std::vector<double>& lower,
                 const std::vector<double>& upper, const std::vector<double>& x0,
                 const TunerOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("TunerOptions: " + why);
  const std::size_t n = lower.size();
  if (n == 0 || upper.size() != n || x0.size() != n) {
    std::ostringstream m;
    m << "Tune: bounds and start must have equal, nonzero length: |lower| = " << lower.size()
      << ", |upper| = " << upper.size() << ", |x0| = " << x0.size();
    throw std::invalid_argument(m.str());
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!(lower[i] < upper[i]) || x0[i] < lower[i] || x0[i] > upper[i]) {
      std::ostringstream m;
      m << "Tune: need lower < upper and x0 inside, at index " << i << ": lower = " << lower[i]
        << ", upper = " << upper[i] << ", x0 = " << x0[i];
      throw std::invalid_argument(m.str());
    }

  Objective obj;
  obj.cost = &cost;
  obj.options = &options;
  obj.start = Clock::now();
  obj.budget = 1 + options.global_evaluations + options.local_evaluations;
  TuneSummary out;

  // The start first, so that the result is never worse than it.
  obj(x0);
  const unsigned dim = static_cast<unsigned>(n);
  nlopt::srand(options.seed);
  bool budget_hit = false;

  if (options.global_evaluations > 0 && !obj.ShouldStop()) {
    const NamedAlgorithm g = *FindGlobalAlgorithm(options.global_algorithm);
    nlopt::opt opt(g.algorithm, dim);
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(&Objective::Call, &obj);
    opt.set_maxeval(options.global_evaluations);
    if (g.needs_local) {
      nlopt::opt local(FindLocalAlgorithm(options.mlsl_local_algorithm)->algorithm, dim);
      local.set_xtol_rel(1e-3);
      local.set_maxeval(std::max(10, options.global_evaluations / 10));
      opt.set_local_optimizer(local);
    }
    obj.phase = "global";
    const long before = obj.evaluations;
    out.global_result = RunPhase(opt, obj, x0, &out.message);
    out.global_evaluations = obj.evaluations - before;
    budget_hit = out.global_result == static_cast<int>(nlopt::MAXEVAL_REACHED);
  }
  if (options.local_evaluations > 0 && !obj.ShouldStop()) {
    nlopt::opt opt(FindLocalAlgorithm(options.local_algorithm)->algorithm, dim);
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(&Objective::Call, &obj);
    opt.set_maxeval(options.local_evaluations);
    opt.set_xtol_rel(options.local_xtol_rel);
    // A first step of 5 % of the box: the global phase has already located
    // the basin.
    std::vector<double> step(n);
    for (std::size_t i = 0; i < n; ++i) step[i] = 0.05 * (upper[i] - lower[i]);
    opt.set_initial_step(step);
    obj.phase = "local";
    const long before = obj.evaluations;
    out.local_result = RunPhase(opt, obj, obj.best_x, &out.message);
    out.local_evaluations = obj.evaluations - before;
    budget_hit = out.local_result == static_cast<int>(nlopt::MAXEVAL_REACHED);
  }

  out.x = obj.best_x;
  out.cost = obj.best;
  out.evaluations = obj.evaluations;
  out.history = std::move(obj.history);
  out.wall_time_s = obj.elapsed();
  if (obj.interrupted)
    out.status = TuneSummary::Status::kInterrupted;
  else if (obj.timed_out)
    out.status = TuneSummary::Status::kTimeLimit;
  else if (out.global_result == static_cast<int>(nlopt::FAILURE) ||
           out.local_result == static_cast<int>(nlopt::FAILURE))
    out.status = TuneSummary::Status::kFailure;
  else if (budget_hit)
    out.status = TuneSummary::Status::kBudget;
  else
    out.status = TuneSummary::Status::kConverged;
  return out;
}

}  // namespace usvtune
