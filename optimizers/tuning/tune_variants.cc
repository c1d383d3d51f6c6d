#include "optimizers/tuning/tune_variants.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/sim/simulator.h"

namespace usvtune {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The scenario set with one variant's gains in every controller.
std::vector<Scenario> WithGains(std::span<const Scenario> scenarios, const GainSpace& space,
                                const Gains& g) {
  std::vector<Scenario> out(scenarios.begin(), scenarios.end());
  for (Scenario& s : out) space.Apply(g, &s);
  return out;
}

// A run that could not be summarized: no metric is defined.
RunSummary UndefinedMetrics() {
  RunSummary m;
  m.status.stable = false;
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  for (ChannelMetrics& c : m.channel) c = {kNan, kNan, kNan, kNan, kNan};
  m.state_min.fill(kNan);
  m.state_max.fill(kNan);
  return m;
}

// The search's objective (equations.md §12, §16.4): the robust cost, and
// with margin constraints the penalty J_c for a stable candidate that
// misses them. An unstable set then costs at least P, so that it ranks
// above every J_c < P whatever the aggregate.
double ConstrainedCost(std::span<const Scenario> scenarios, const GainSpace& space, const Gains& g,
                       const Scenario& margin_scenario, const TuneVariantsOptions& options) {
  const RobustCost c =
      EvaluateRobustCost(WithGains(scenarios, space, g), options.cost, options.robust);
  if (!options.constraints.active()) return c.value;
  const double P = options.cost.penalty;
  if (!c.all_stable()) return c.value >= P ? c.value : P + c.value;
  Scenario m = margin_scenario;
  space.Apply(g, &m);
  double d = std::numeric_limits<double>::infinity();
  try {
    d = MarginDeficit(ScenarioLoopMargins(m), options.constraints);
  } catch (const std::exception&) {
    // A candidate the analysis refuses is not feasible (d = ∞): the cost never throws.
  }
  return d > 0.0 ? MarginPenalty(d, P) : c.value;
}

}  // namespace

bool TuneVariantsOptions::IsValid(std::string* error) const {
  if (!cost.IsValid(error) || !robust.IsValid(error) || !gains.IsValid(error) ||
      !tuner.IsValid(error) || !constraints.IsValid(error))
    return false;
  std::ostringstream why;
  if (variants.empty())
    why << "variants: the list is empty; name at least one controller variant";
  else if (!(max_time_s >= 0.0 && std::isfinite(max_time_s)))
    why << "max_time_s = " << max_time_s << " must be >= 0 and finite";
  else if (!(steady_start_s >= 0.0 && std::isfinite(steady_start_s)))
    why << "steady_start_s = " << steady_start_s << " must be >= 0 and finite";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

const TunedVariant* TuneVariantsSummary::best() const {
  const TunedVariant* out = nullptr;
  for (const TunedVariant& v : variants)
    if (!out || v.cost.value < out->cost.value) out = &v;
  return out;
}

std::string TuneVariantsSummary::BriefReport() const {
  std::ostringstream s;
  s << variants.size() << " variant" << (variants.size() == 1 ? "" : "s") << " tuned in "
    << wall_time_s << " s";
  if (const TunedVariant* b = best())
    s << "; best " << b->variant.name() << ": cost " << b->cost.value << " (baseline "
      << b->baseline_cost << ")";
  if (interrupted) s << "; interrupted";
  return s.str();
}

double TimeBudgetShare(double total_s, double used_s, std::size_t variants_left) {
  if (!(total_s > 0.0)) return 0.0;
  return std::max(
      1e-3, (total_s - used_s) / static_cast<double>(std::max<std::size_t>(1, variants_left)));
}

TuneVariantsSummary TuneVariants(std::span<const Scenario> scenarios, const AdrcOptions& start,
                                 const TuneVariantsOptions& options) {
  ControllerOptions c;
  c.adrc = start;
  return TuneVariants(scenarios, c, options);
}

TuneVariantsSummary TuneVariants(std::span<const Scenario> scenarios,
                                 const ControllerOptions& start,
                                 const TuneVariantsOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("TuneVariantsOptions: " + why);
  if (scenarios.empty()) throw std::invalid_argument("TuneVariants: the scenario set is empty");

  const auto t0 = Clock::now();
  const std::size_t n = options.variants.size();
  TuneVariantsSummary out;
  for (std::size_t v = 0; v < n && !out.interrupted; ++v) {
    TunedVariant r;
    r.variant = options.variants[v];
    const GainSpace space(r.variant, options.gains);
    // The start's gains as the config holds them: the baseline is the cost
    // of what the user would run without tuning, not of its clamped image.
    const Gains start_gains = ControllerGains(start, r.variant);
    r.has_omegad = space.has_omegad();
    const Scenario& margin_scenario =
        options.margin_scenario ? *options.margin_scenario : scenarios.front();
    const CostFunction cost = [&](const std::vector<double>& x) {
      return ConstrainedCost(scenarios, space, space.Decode(x), margin_scenario, options);
    };
    r.baseline_cost =
        EvaluateRobustCost(WithGains(scenarios, space, start_gains), options.cost, options.robust)
            .value;

    // The share is taken after the baseline, which counts against it.
    r.time_budget_s = TimeBudgetShare(options.max_time_s, SecondsSince(t0), n - v);
    TunerOptions tuner = options.tuner;
    tuner.max_time_s = r.time_budget_s;
    tuner.stop = options.stop;
    tuner.progress = options.progress;
    if (options.begin) options.begin(r.variant);
    r.search = Tune(cost, space.lower(), space.upper(), space.Encode(start_gains), tuner);
    if (options.end) options.end(r.variant, r.search);

    r.gains = space.Decode(r.search.x);
    r.on_bound = FindBoundHits(space, r.search.x);
    const std::vector<Scenario> tuned = WithGains(scenarios, space, r.gains);
    r.cost = EvaluateRobustCost(tuned, options.cost, options.robust);
    Scenario analysed = margin_scenario;
    space.Apply(r.gains, &analysed);
    r.margins = ScenarioLoopMargins(analysed);
    r.constraints_met =
        !options.constraints.active() || MarginDeficit(r.margins, options.constraints) == 0.0;
    try {
      r.metrics = Summarize(Simulator(tuned.front()), options.steady_start_s);
    } catch (const std::exception&) {
      r.metrics = UndefinedMetrics();  // r.cost says why (status invalid)
    }
    // A stop that came after the search ended still ends the list.
    out.interrupted =
        r.search.interrupted() || (options.stop && options.stop->load(std::memory_order_relaxed));
    out.variants.push_back(std::move(r));
  }
  out.wall_time_s = SecondsSince(t0);
  return out;
}

}  // namespace usvtune
