#include "io/summary_writer.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <sstream>
#include <utility>

#include "core/text/number_text.h"

namespace usvtune {
namespace {

using nlohmann::json;

json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

struct Metric {
  const char* name;
  double ChannelMetrics::*field;
};
constexpr Metric kMetrics[] = {
    {"rms_error", &ChannelMetrics::rms_error},
    {"max_steady_error", &ChannelMetrics::max_steady_error},
    {"iae", &ChannelMetrics::iae},
    {"effort", &ChannelMetrics::effort},
    {"tau_rms", &ChannelMetrics::tau_rms},
};
// An open-loop run follows no reference: only its excitation is a metric.
constexpr std::span<const Metric> kOpenLoopMetrics(kMetrics + 3, 2);

// The channel keys of the summary; the first three of the state names.
constexpr const char* kStateNames[6] = {"x", "y", "psi", "u", "v", "r"};
constexpr std::span<const char* const> kChannelNames(kStateNames, 3);

bool IsOpenLoop(const LoadedConfig& config) {
  return config.scenario.controller.type == ControllerOptions::Type::kOpenLoop;
}
std::span<const Metric> MetricsOf(const LoadedConfig& config) {
  return IsOpenLoop(config) ? kOpenLoopMetrics : std::span<const Metric>(kMetrics);
}

// The PID's effective gains per channel (equations.md §15), whether they came
// from ωc by (15.4) or were given.
std::array<PidGains, 3> PidChannelGains(const Scenario& s) {
  return {s.controller.pid.ChannelGains(0), s.controller.pid.ChannelGains(1),
          s.controller.pid.ChannelGains(2)};
}
json PidGainList(const std::array<PidGains, 3>& g, double PidGains::*field) {
  return json::array({g[0].*field, g[1].*field, g[2].*field});
}
constexpr std::pair<const char*, double PidGains::*> kPidFields[] = {{"kp", &PidGains::kp},
                                                                     {"ki", &PidGains::ki},
                                                                     {"kd", &PidGains::kd},
                                                                     {"omegaf", &PidGains::omegaf},
                                                                     {"tt", &PidGains::tt}};

// [10, 10, 10] rather than JSON's [10.0,10.0,10.0].
std::string List(const json& v) {
  if (v.is_number()) return Num(v.get<double>(), 6);
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + List(v[i]);
  return out + "]";
}

}  // namespace

nlohmann::ordered_json SummaryToJson(const RunSummary& summary, const LoadedConfig& config) {
  const Scenario& s = config.scenario;
  nlohmann::ordered_json out;
  out["stable"] = summary.status.stable;
  if (!summary.status.stable) {
    out["failure"] = RunFailureName(summary.status.failure);
    out["t_fail"] = summary.status.t_fail;
  }
  out["samples"] = summary.status.samples;
  out["steady_start"] = summary.steady_start;
  out["T"] = s.sim.T;
  out["Ts"] = s.sim.Ts;
  const json& controller = config.resolved.at("controller");
  out["controller"] = controller.at("type");
  if (s.controller.type == ControllerOptions::Type::kAdrc) {
    for (const char* key : {"observer", "observer_form", "omega0", "omegac", "omegad"})
      out[key] = controller.at(key);
  } else if (s.controller.type == ControllerOptions::Type::kPid) {
    out["omegac"] = controller.at("omegac");
    const std::array<PidGains, 3> g = PidChannelGains(s);
    for (const auto& [key, field] : kPidFields) out[key] = PidGainList(g, field);
  }
  for (int i = 0; i < 3; ++i) {
    nlohmann::ordered_json& c = out["channels"][kChannelNames[i]];
    for (const Metric& m : MetricsOf(config)) c[m.name] = Finite(summary.channel[i].*m.field);
  }
  if (IsOpenLoop(config))
    for (int j = 0; j < 6; ++j)
      out["state_range"][kStateNames[j]] = {Finite(summary.state_min[j]),
                                            Finite(summary.state_max[j])};
  out["config"] = config.resolved;
  return out;
}

std::string FormatSummaryTable(const RunSummary& summary, const LoadedConfig& config) {
  const Scenario& s = config.scenario;
  std::ostringstream out;
  if (s.controller.type == ControllerOptions::Type::kAdrc) {
    const json& c = config.resolved.at("controller");
    out << "controller: " << c.at("observer").get<std::string>() << " ("
        << c.at("observer_form").get<std::string>() << "), omega0 = " << List(c.at("omega0"))
        << ", omegac = " << List(c.at("omegac")) << ", omegad = " << List(c.at("omegad")) << "\n";
  } else if (s.controller.type == ControllerOptions::Type::kPid) {
    const json& c = config.resolved.at("controller");
    const std::array<PidGains, 3> g = PidChannelGains(s);
    out << "controller: PID";
    if (!c.at("omegac").is_null()) out << " (omegac = " << List(c.at("omegac")) << ")";
    for (const auto& [key, field] : kPidFields)
      out << ", " << key << " = " << List(PidGainList(g, field));
    out << "\n";
  } else {
    out << "controller: open loop\n";
  }
  out << "horizon: T = " << Num(s.sim.T, 6) << " s, Ts = " << Num(s.sim.Ts, 6)
      << " s; steady window from t = " << Num(summary.steady_start, 6) << " s\n\n";

  constexpr int kNameWidth = 8, kWidth = 18;
  char cell[64];
  std::snprintf(cell, sizeof(cell), "%-*s", kNameWidth, "channel");
  out << cell;
  for (const Metric& m : MetricsOf(config)) {
    std::snprintf(cell, sizeof(cell), "%*s", kWidth, m.name);
    out << cell;
  }
  out << "\n";
  for (int i = 0; i < 3; ++i) {
    std::snprintf(cell, sizeof(cell), "%-*s", kNameWidth, kChannelNames[i]);
    out << cell;
    for (const Metric& m : MetricsOf(config)) {
      std::snprintf(cell, sizeof(cell), "%*.6g", kWidth, summary.channel[i].*m.field);
      out << cell;
    }
    out << "\n";
  }
  out << "(units: x, y in m, N; psi in rad, N m)\n";
  if (IsOpenLoop(config)) {
    out << "\nopen loop: no reference is tracked; the excitation above, the states reached:\n";
    std::snprintf(cell, sizeof(cell), "%-*s%*s%*s\n", kNameWidth, "state", kWidth, "min", kWidth,
                  "max");
    out << cell;
    for (int j = 0; j < 6; ++j) {
      std::snprintf(cell, sizeof(cell), "%-*s%*.6g%*.6g\n", kNameWidth, kStateNames[j], kWidth,
                    summary.state_min[j], kWidth, summary.state_max[j]);
      out << cell;
    }
    out << "(units: x, y in m; psi in rad; u, v in m/s; r in rad/s)\n";
  } else if (!summary.status.stable) {
    out << "(max_steady_error is nan: the run stopped before its steady window ended; the other "
           "figures cover the samples up to the failure)\n";
  }
  out << "\n";
  if (summary.status.stable) {
    out << "status: stable (" << summary.status.samples << " samples)\n";
  } else {
    out << "status: UNSTABLE at t = " << Num(summary.status.t_fail, 6) << " s ("
        << RunFailureName(summary.status.failure) << ")\n";
  }
  return out.str();
}

}  // namespace usvtune
