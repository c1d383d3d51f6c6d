#include "io/tuning/analyzed_controllers.h"

#include <limits>
#include <optional>
#include <utility>

#include "io/tuning/tune_config_reader.h"
#include "io/tuning/tuned_gains_reader.h"
#include "optimizers/tuning/gain_space.h"

namespace usvtune {

std::vector<AnalyzedController> AnalyzeControllers(const LoadedConfig& config,
                                                   const std::string& config_name,
                                                   const std::string& gains_path,
                                                   const std::string& variant_name) {
  const Scenario& base = config.scenario;
  if (base.controller.type == ControllerOptions::Type::kOpenLoop)
    throw ConfigError(config_name +
                      ": controller.type: the loop analysis needs an ADRC or PID controller");
  std::vector<std::pair<ControllerVariant, std::optional<Gains>>> list;
  if (gains_path.empty()) {
    if (!variant_name.empty())
      throw ConfigError("--variant " + variant_name +
                        ": selects a variant of a --gains file; without --gains the config's "
                        "controller is analysed");
    list.emplace_back(base.controller.type == ControllerOptions::Type::kPid
                          ? ControllerVariant::Pid()
                          : ControllerVariant::Adrc(base.controller.adrc.observer),
                      std::nullopt);
  } else {
    const TunedGains tuned = LoadTunedGainsFile(gains_path);
    if (!variant_name.empty()) {
      const std::vector<ControllerVariant> v = ParseVariantList(variant_name);
      if (v.size() != 1) throw ConfigError("--variant " + variant_name + ": name one variant");
      if (!tuned.by_variant.count(v[0]))
        throw ConfigError(gains_path + ": variants: holds no " + v[0].name() + " (--variant " +
                          variant_name + ")");
      list.emplace_back(v[0], tuned.by_variant.at(v[0]));
    } else {
      for (const auto& [kind, gains] : tuned.by_variant) list.emplace_back(kind, gains);
    }
  }
  std::vector<AnalyzedController> out;
  for (const auto& [kind, gains] : list) {
    Scenario s = base;
    if (gains) GainSpace(kind, GainSpaceOptions{}).Apply(*gains, &s);
    AnalyzedController c;
    c.variant = kind;
    c.has_omegad = kind.has_omegad();
    if (kind.is_pid()) {
      // The gains as analysed; explicit Kp, Ki, Kd have no ωc (NaN).
      const PidOptions& p = s.controller.pid;
      c.gains.omegac = p.omegac;
      if (p.gains) c.gains.omegac.fill(std::numeric_limits<double>::quiet_NaN());
      c.gains.omegaf = p.omegaf;
    } else {
      const AdrcOptions& o = s.controller.adrc;
      c.gains.omega0 = o.omega0;
      c.gains.omegac = o.omegac;
      for (int i = 0; i < 3; ++i) c.gains.omegad[i] = o.omegad[i].empty() ? 0.0 : o.omegad[i][0];
    }
    c.channels = AnalyzeScenarioLoops(s);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace usvtune
