// Tunes a list of controller variants (the six observers, the PID), one after another, on one
// scenario set: for each, the robust cost of equations.md §11–§12.1 over the gain space of §12.2,
// searched as in §12.3 from the same start gains. What `usvtune tune` runs; it sees scenarios and
// cost options, never a file.
//
// The start gains are also each variant's baseline: the cost they give
// unclamped, as the config holds them, which the search (starting from
// them clamped into the box) is meant to beat. A wall-clock limit is
// shared among the variants not yet tuned, so that time one variant leaves
// unused goes to the others. A stop (the flag, or a variant's search
// interrupted) ends the list after the variant being tuned, which keeps
// its best point so far.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/robust_cost.h"
#include "core/estimation/eso_design.h"
#include "core/sim/controller_variant.h"
#include "core/sim/cost.h"
#include "core/sim/gains.h"
#include "core/sim/run_metrics.h"
#include "core/sim/scenario.h"
#include "optimizers/tuning/bound_flags.h"
#include "optimizers/tuning/gain_space.h"
#include "optimizers/tuning/margin_constraint.h"
#include "optimizers/tuning/scenario_margins.h"
#include "optimizers/tuning/tuner.h"

namespace usvtune {

struct TuneVariantsOptions {
  std::vector<ControllerVariant> variants;  // tuned in this order; at least one
  CostOptions cost;                         // J of one run (equations.md §11)
  RobustCostOptions robust;                 // the aggregate over the scenarios (§12.1)
  GainSpaceOptions gains;                   // the search box (§12.2)
  // Loop-margin constraints (§16.4), enforced by a penalty in the search;
  // the margins are those of `margin_scenario` (default: the first of the
  // set) at the candidate's gains.
  MarginConstraints constraints;
  std::optional<Scenario> margin_scenario;
  // Each variant's search (§12.3). Its max_time_s, stop and progress are
  // replaced by the fields below.
  TunerOptions tuner;
  double max_time_s = 0.0;      // wall-clock limit over all variants [s]; 0: none
  double steady_start_s = 0.0;  // steady window of the first scenario's metrics [s]
  // Set (e.g. by a SIGINT handler) to stop at the next evaluation.
  const std::atomic<bool>* stop = nullptr;
  // Reporting, all optional: `begin` before a variant's search, `progress`
  // after each of its evaluations (the callee rate-limits its output),
  // `end` once its search is over, before its result is evaluated.
  std::function<void(ControllerVariant)> begin;
  std::function<void(const TuneProgress&)> progress;
  std::function<void(ControllerVariant, const TuneSummary&)> end;

  // The nested options' messages are passed on as they are (they name
  // their own fields).
  bool IsValid(std::string* error) const;
};

struct TunedVariant {
  ControllerVariant variant;
  bool has_omegad = false;         // ωd was searched (HESO, NHESO)
  double baseline_cost = 0.0;      // robust cost at the start gains
  Gains gains;                     // the best point found
  RobustCost cost;                 // at `gains`: the aggregate and each scenario's terms
  RunSummary metrics;              // of the first scenario at `gains`
  TuneSummary search;              // status, evaluations, NLopt codes, wall time
  double time_budget_s = 0.0;      // this variant's share of max_time_s; 0: none
  std::vector<BoundHit> on_bound;  // gains that ended on a search bound
  // At `gains`, of the margin scenario, per channel (x, y, ψ).
  std::array<LoopMargins, 3> margins;
  bool constraints_met = true;  // MarginDeficit(margins) == 0
};

struct TuneVariantsSummary {
  // In the order tuned; after a stop, only those tuned so far.
  std::vector<TunedVariant> variants;
  bool interrupted = false;  // a stop ended the list
  double wall_time_s = 0.0;

  // The lowest cost (the first of equals); nullptr when none was tuned.
  const TunedVariant* best() const;
  std::string BriefReport() const;
};

// The time limit of the next variant's search: what is left of `total_s`
// after `used_s`, shared equally among the `variants_left` (≥ 1) not yet
// tuned, but at least 1 ms, so that each still evaluates its start. 0 (no
// limit) when total_s is 0.
double TimeBudgetShare(double total_s, double used_s, std::size_t variants_left);

// Tunes options.variants over `scenarios` (each tuned variant's gains
// applied to every one of them), starting from the gains of `start` (its
// first ωd per channel, 1 rad/s if none; for the PID the ωc and ωf of
// its PidOptions, see ControllerGains). Throws std::invalid_argument
// for invalid options or an empty scenario set; never for a bad candidate.
TuneVariantsSummary TuneVariants(std::span<const Scenario> scenarios,
                                 const ControllerOptions& start,
                                 const TuneVariantsOptions& options);
// The same with the ADRC start gains `start` and the PidOptions defaults.
TuneVariantsSummary TuneVariants(std::span<const Scenario> scenarios, const AdrcOptions& start,
                                 const TuneVariantsOptions& options);

}  // namespace usvtune
