#include "io/identification/hull_file.h"

#include <cmath>

namespace usvtune {
namespace {

using nlohmann::ordered_json;

ordered_json Num(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

}  // namespace

ordered_json HullResultJson(const HullIdentificationResult& r, const std::vector<std::string>& logs,
                            const ordered_json& config) {
  constexpr int P = HullParams::kSize;
  ordered_json j;
  ordered_json params, std_dev, ci, flags, initial, fixed = ordered_json::array();
  ordered_json at_bound = ordered_json::array();
  ordered_json names = ordered_json::array();
  for (int i = 0; i < P; ++i) {
    const std::string n(HullParams::kNames[i]);
    names.push_back(n);
    params[n] = r.theta[i];
    std_dev[n] = Num(r.std_dev[i]);
    ci[n] = ordered_json::array({Num(r.lower95[i]), Num(r.upper95[i])});
    flags[n] = r.flag[i];
    initial[n] = r.initial[i];
    if (r.fixed[i]) fixed.push_back(n);
    if (r.at_bound[i]) at_bound.push_back(n);
  }
  j["params"] = params;
  j["std"] = std_dev;
  j["ci95"] = ci;
  j["flags"] = flags;
  j["fixed"] = fixed;
  j["at_bound"] = at_bound;  // free, but ended on a bound (std 0, held for the covariance)
  j["initial"] = initial;
  ordered_json matrix = ordered_json::array();
  for (int i = 0; i < P; ++i) {
    ordered_json row = ordered_json::array();
    for (int k = 0; k < P; ++k)
      row.push_back(Num(r.summary.covariance_ok ? r.correlation(i, k) : NAN));
    matrix.push_back(row);
  }
  j["correlation"] = {{"names", names}, {"matrix", matrix}};
  if (r.has_bias)
    j["bias"] = {{"value", {r.bias[0], r.bias[1], r.bias[2]}},
                 {"std", {Num(r.bias_std[0]), Num(r.bias_std[1]), Num(r.bias_std[2])}}};
  // The identified actuator parameters (equations.md §13.8), not the
  // gains g behind them.
  if (r.has_gain) {
    ordered_json act = ordered_json::object();
    for (const GainEstimate& g : r.gain_estimates)
      act[g.name] = {{"value", g.value},
                     {"initial", g.initial},
                     {"std", Num(g.std_dev)},
                     {"ci95", {Num(g.lower95), Num(g.upper95)}},
                     {"flag", g.flag}};
    j["actuators"] = act;
  }
  ordered_json noise, est, val;
  for (int c = 0; c < kIdentChannels; ++c) {
    if (!r.used[c]) continue;
    const std::string n(kIdentChannelNames[c]);
    noise[n] = {{"value", Num(r.noise_std[c])},
                {"estimated", r.noise_estimated[c]},
                {"discretization", Num(r.discretization_std[c])}};
    est[n] = Num(r.nrmse_estimation[c]);
    val[n] = Num(r.nrmse_validation[c]);
  }
  j["noise_std"] = noise;
  j["nrmse"] = {{"estimation", est}, {"validation", val}};
  j["samples"] = {{"estimation", r.samples_estimation}, {"validation", r.samples_validation}};
  const HullIdentificationSummary& s = r.summary;
  j["solver"] = {
      {"status", s.status == HullIdentificationSummary::Status::kConverged       ? "converged"
                 : s.status == HullIdentificationSummary::Status::kNoConvergence ? "no_convergence"
                                                                                 : "failure"},
      {"termination", s.termination},
      {"message", s.message},
      {"iterations", s.iterations},
      {"fits", s.fits},
      {"time_s", s.time_s},
      {"solver_time_s", s.solver_time_s},
      {"initial_cost", Num(s.initial_cost)},
      {"final_cost", Num(s.final_cost)},
      {"segments", s.segments},
      {"residuals", s.residuals},
      {"parameters", s.parameters},
      {"covariance", s.covariance_ok},
      {"exact_fit", r.exact_fit}};
  j["warnings"] = r.warnings;
  j["logs"] = logs;
  j["config"] = config;
  return j;
}

}  // namespace usvtune
