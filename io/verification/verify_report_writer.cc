#include "io/verification/verify_report_writer.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "io/atomic_file.h"
#include "io/shortest_number.h"

namespace usvtune {
namespace {

using nlohmann::ordered_json;
constexpr std::array<const char*, 3> kChannels = {"x", "y", "psi"};

ordered_json Num(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

std::string MetricName(const MonteCarloMetric& m) {
  return m.channel < 0 ? m.name : m.name + "_" + kChannels[m.channel];
}
std::string MetricName(const MetricPercentiles& m) {
  return m.channel < 0 ? m.name : m.name + "_" + kChannels[m.channel];
}

ordered_json RunJson(const MonteCarloRun& r, const Scenario& draw) {
  ordered_json j;
  j["stable"] = r.status.stable;
  j["failure"] = RunFailureName(r.status.failure);
  j["t_fail"] = r.status.stable ? ordered_json(nullptr) : ordered_json(r.status.t_fail);
  j["severity"] = Num(r.severity);
  for (const MonteCarloMetric& m : MonteCarloMetrics())
    j[MetricName(m)] = Num(m.value(r, m.channel));
  if (draw.controller.type == ControllerOptions::Type::kAdrc) j["b0"] = draw.controller.adrc.b0;
  for (int i = 0; i < HullParams::kSize; ++i)
    j["plant"][std::string(HullParams::kNames[i])] = draw.plant[i];
  return j;
}

std::string Fmt(double x) {
  if (!std::isfinite(x)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

}  // namespace

ordered_json VerifyJson(const VerifyConfig& config, const VerifyResults& res) {
  const MonteCarloSummary& s = res.summary;
  ordered_json j;
  j["config"] = res.config_path;
  j["gains"] = res.gains;
  j["samples"] = res.runs.size();
  j["rejected"] = res.rejected;
  j["p_stable"] = {{"estimate", s.stable.estimate}, {"lower95", s.stable.lower},
                   {"upper95", s.stable.upper},     {"stable", s.stable.successes},
                   {"unstable", s.unstable},        {"interval", "Wilson, z = 1.96"}};
  const MonteCarloRun& w = res.runs[static_cast<std::size_t>(s.worst)];
  j["worst"] = {{"run", s.worst},
                {"rule",
                 "the first unstable run, else the stable run of largest max_i max_steady_error_i "
                 "/ error_bound_i"},
                {"stable", w.status.stable},
                {"severity", Num(w.severity)}};
  ordered_json metrics = ordered_json::array();
  for (const MetricPercentiles& m : s.metrics)
    metrics.push_back({{"metric", MetricName(m)},
                       {"p50", Num(m.p50)},
                       {"p95", Num(m.p95)},
                       {"p99", Num(m.p99)},
                       {"max", Num(m.max)}});
  j["statistics_over_stable_runs"] = metrics;
  j["uncertainty"] = config.resolved_uncertainty;
  j["scenario"] = config.scenario.resolved;
  j["steady_start"] = config.scenario.steady_start;
  ordered_json runs = ordered_json::array();
  for (std::size_t i = 0; i < res.runs.size(); ++i)
    runs.push_back(RunJson(res.runs[i], res.draws[i]));
  j["runs"] = runs;
  return j;
}

std::string FormatVerifySummary(const VerifyConfig&, const VerifyResults& res) {
  const MonteCarloSummary& s = res.summary;
  std::ostringstream o;
  o << "P(stable) = " << Fmt(s.stable.estimate) << " (" << s.stable.successes << " of "
    << s.stable.trials << "), 95 % Wilson interval [" << Fmt(s.stable.lower) << ", "
    << Fmt(s.stable.upper) << "]; " << s.unstable << " unstable, " << res.rejected
    << " draws redrawn\n";
  o << "worst draw: run " << s.worst << "\n\n";
  o << "| metric (stable runs) | P50 | P95 | P99 | max |\n|---|---|---|---|---|\n";
  for (const MetricPercentiles& m : s.metrics)
    o << "| " << MetricName(m) << " | " << Fmt(m.p50) << " | " << Fmt(m.p95) << " | " << Fmt(m.p99)
      << " | " << Fmt(m.max) << " |\n";
  return o.str();
}

void WriteVerifyOutputs(const std::filesystem::path& dir, const VerifyConfig& config,
                        const VerifyResults& res) {
  {
    AtomicFile f((dir / "verify.json").string());
    f.stream() << VerifyJson(config, res).dump(2) << "\n";
    f.Commit();
  }
  {
    AtomicFile f((dir / "runs.csv").string());
    std::ostream& out = f.stream();
    out << "run,stable,failure,t_fail,severity";
    for (const MonteCarloMetric& m : MonteCarloMetrics()) out << "," << MetricName(m);
    out << ",b0";
    for (std::string_view n : HullParams::kNames) out << ",plant_" << n;
    out << "\n";
    // The shortest form that reads back to the same double, as the other CSVs.
    char b[kShortestNumberRoom];
    const auto num = [&](double x) {
      return std::isfinite(x) ? std::string(b, WriteShortestNumber(b, x)) : std::string();
    };
    for (std::size_t i = 0; i < res.runs.size(); ++i) {
      const MonteCarloRun& r = res.runs[i];
      const Scenario& d = res.draws[i];
      out << i << "," << r.status.stable << "," << RunFailureName(r.status.failure) << ","
          << (r.status.stable ? "" : num(r.status.t_fail)) << "," << num(r.severity);
      for (const MonteCarloMetric& m : MonteCarloMetrics())
        out << "," << num(m.value(r, m.channel));
      out << "," << num(d.controller.adrc.b0);
      for (int j = 0; j < HullParams::kSize; ++j) out << "," << num(d.plant[j]);
      out << "\n";
    }
    f.Commit();
  }
  {
    AtomicFile f((dir / "report.md").string());
    f.stream() << "# usvtune verify\n\nconfig: `" << res.config_path << "`, gains: " << res.gains
               << ", " << res.runs.size() << " draws\n\n"
               << FormatVerifySummary(config, res)
               << "\nPercentiles are over the stable runs only (type 7); the unstable runs are "
                  "counted apart. worst_draw.json reruns the worst draw with `usvtune simulate "
                  "-c`.\n";
    f.Commit();
  }
  {
    AtomicFile f((dir / "worst_draw.json").string());
    f.stream() << DrawnScenarioConfig(config.scenario,
                                      res.draws[static_cast<std::size_t>(res.summary.worst)])
                      .dump(2)
               << "\n";
    f.Commit();
  }
}

}  // namespace usvtune
