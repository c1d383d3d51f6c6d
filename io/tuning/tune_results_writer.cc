#include "io/tuning/tune_results_writer.h"

#include <array>
#include <vector>

#include "io/summary_writer.h"
#include "io/tuning/loop_margins_json.h"

namespace usvtune {
namespace {

using nlohmann::ordered_json;

ordered_json Triple(const std::array<double, 3>& a) {
  return ordered_json::array({a[0], a[1], a[2]});
}

ordered_json BreakdownJson(const CostBreakdown& b) {
  ordered_json j = {{"status", CostStatusName(b.status)},
                    {"total", b.total},
                    {"error", b.error},
                    {"effort", b.effort},
                    {"rate", b.rate},
                    {"penalty", b.penalty},
                    {"spectral_radius", b.spectral_radius}};
  if (b.status == CostStatus::kUnstableRun) j["t_fail"] = b.t_fail;
  if (!b.message.empty()) j["message"] = b.message;
  return j;
}

ordered_json OnBoundJson(const TunedVariant& r) {
  ordered_json list = ordered_json::array();
  for (const BoundHit& h : r.on_bound) list.push_back(h.Label());
  return list;
}

// The loop margins per channel (equations.md §16); NaN and ±inf are null.
ordered_json MarginsJson(const TunedVariant& r) {
  ordered_json out = ordered_json::object();
  static const char* const kChannels[] = {"x", "y", "psi"};
  for (int c = 0; c < 3; ++c) out[kChannels[c]] = LoopMarginsToJson(r.margins[c]);
  return out;
}

// [[evaluation, best cost so far], …] at each improvement.
ordered_json HistoryJson(const TuneSummary& s) {
  ordered_json list = ordered_json::array();
  for (const auto& [eval, best] : s.history) list.push_back(ordered_json::array({eval, best}));
  return list;
}

ordered_json VariantJson(const TunedVariant& r, const TuneConfig& config) {
  ordered_json gains = ordered_json::object();
  if (r.variant.is_pid()) {
    gains = {{"omegac", Triple(r.gains.omegac)}, {"omegaf", Triple(r.gains.omegaf)}};
  } else {
    gains = {{"omega0", Triple(r.gains.omega0)}, {"omegac", Triple(r.gains.omegac)}};
    if (r.has_omegad) gains["omegad"] = Triple(r.gains.omegad);
  }
  ordered_json scen = ordered_json::array();
  for (std::size_t i = 0; i < r.cost.scenarios.size(); ++i)
    scen.push_back(
        {{"name", config.scenario_names[i]}, {"breakdown", BreakdownJson(r.cost.scenarios[i])}});
  // The simulate summary's per-channel metrics, of the config that ran.
  LoadedConfig first = config.scenarios.front();
  GainSpace(r.variant, config.gains).Apply(r.gains, &first.scenario);
  const ordered_json summary = SummaryToJson(r.metrics, first);
  return {{"observer", r.variant.name()},
          {"gains", gains},
          {"cost", r.cost.value},
          {"default_cost", r.baseline_cost},
          {"stable", r.cost.all_stable()},
          {"breakdown",
           r.cost.scenarios.size() == 1 ? BreakdownJson(r.cost.scenarios[0]) : ordered_json(scen)},
          {"channels", summary["channels"]},
          {"evaluations", r.search.evaluations},
          {"global_evaluations", r.search.global_evaluations},
          {"local_evaluations", r.search.local_evaluations},
          {"wall_time_s", r.search.wall_time_s},
          {"algorithms",
           {{"global", config.tuner.global_algorithm}, {"local", config.tuner.local_algorithm}}},
          {"seed", config.tuner.seed},
          {"nlopt_result", {{"global", r.search.global_result}, {"local", r.search.local_result}}},
          {"status", TuneStatusName(r.search.status)},
          {"on_bound", OnBoundJson(r)},
          {"history", HistoryJson(r.search)},
          {"margins", MarginsJson(r)},
          {"constraints_met", r.constraints_met}};
}

}  // namespace

nlohmann::json BestConfig(const TunedVariant& r, const TuneConfig& config) {
  nlohmann::json c = config.base.resolved;
  c.erase("tune");
  nlohmann::json& ctl = c["controller"];
  const auto vec = [](const std::array<double, 3>& a) {
    return std::vector<double>(a.begin(), a.end());
  };
  if (r.variant.is_pid()) {
    // A PID by bandwidth (15.4), with the base's mapping and limits.
    nlohmann::json pid = {{"type", "pid"},
                          {"omegac", vec(r.gains.omegac)},
                          {"omegaf", vec(r.gains.omegaf)},
                          {"tt", nullptr}};
    for (const char* key : {"mapping", "feedforward", "tau_max", "tau_rate_max"})
      if (ctl.contains(key)) pid[key] = ctl[key];
    ctl = std::move(pid);
    return c;
  }
  if (ctl.value("type", "adrc") != "adrc") {
    // A PID base config: an ADRC controller with the base's actuation.
    nlohmann::json adrc = {{"type", "adrc"}};
    for (const char* key : {"mapping", "feedforward", "tau_max", "tau_rate_max"})
      if (ctl.contains(key)) adrc[key] = ctl[key];
    ctl = std::move(adrc);
  }
  ctl["observer"] = ObserverName(r.variant.observer());
  ctl["omega0"] = vec(r.gains.omega0);
  ctl["omegac"] = vec(r.gains.omegac);
  if (r.has_omegad) ctl["omegad"] = vec(r.gains.omegad);
  return c;
}

ordered_json TuneResultsToJson(const TuneVariantsSummary& results, const TuneConfig& config,
                               const std::string& config_path) {
  ordered_json doc = {{"kind", kTuneResultsKind},
                      {"version", kTuneResultsVersion},
                      {"config", config_path},
                      {"interrupted", results.interrupted},
                      {"seed", config.tuner.seed},
                      {"tune", config.resolved_tune},
                      {"variants", ordered_json::array()}};
  for (const TunedVariant& r : results.variants) doc["variants"].push_back(VariantJson(r, config));
  if (const TunedVariant* best = results.best()) {
    doc["best"] = {{"observer", best->variant.name()}, {"cost", best->cost.value}};
    doc["best_config"] = BestConfig(*best, config);
  }
  return doc;
}

void WriteTuneResults(std::ostream& out, const TuneVariantsSummary& results,
                      const TuneConfig& config, const std::string& config_path) {
  out << TuneResultsToJson(results, config, config_path).dump(2) << "\n";
}

}  // namespace usvtune
