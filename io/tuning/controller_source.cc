#include "io/tuning/controller_source.h"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "io/config_reader.h"
#include "io/export/tuned_file_config.h"
#include "io/tuning/tune_config_reader.h"
#include "io/tuning/tune_results_writer.h"
#include "io/tuning/tuned_gains_reader.h"
#include "optimizers/tuning/gain_space.h"

namespace usvtune {

ControllerSource LoadControllerSource(const ControllerSourceSpec& flags) {
  if (flags.config.empty() && flags.gains.empty())
    throw ConfigError("give --gains tuned.json (a usvtune tune --out file) or --config cfg.json");
  if (flags.gains.empty() && !flags.variant.empty())
    throw ConfigError("--variant " + flags.variant +
                      ": selects a variant of a --gains file; without --gains the config's "
                      "controller is used");
  ControllerSource out;
  std::optional<LoadedConfig> config;
  std::optional<ControllerVariant> variant;
  Gains gains;
  if (!flags.gains.empty()) {
    const TunedFileConfig extra = LoadTunedFileConfig(flags.gains);
    if (extra.kind && *extra.kind != kTuneResultsKind)
      throw ConfigError(flags.gains + ": kind: \"" + *extra.kind +
                        "\": --gains expects the results file of usvtune tune --out, of kind \"" +
                        kTuneResultsKind +
                        "\" (a controller file of usvtune export replays with --controller)");
    const TunedGains tuned = LoadTunedGainsFile(flags.gains);
    std::string name = flags.variant;
    if (name.empty()) {
      if (!extra.best)
        throw ConfigError(flags.gains + ": best: missing, so name the variant with --variant");
      name = *extra.best;
    }
    const std::vector<ControllerVariant> v = ParseVariantList(name);
    if (v.size() != 1) throw ConfigError("--variant " + name + ": name one variant");
    if (!tuned.by_variant.count(v[0]))
      throw ConfigError(flags.gains + ": variants: holds no " + std::string(v[0].name()) +
                        (flags.variant.empty() ? "" : " (--variant " + flags.variant + ")"));
    if (v[0].is_pid())
      throw ConfigError(
          "--variant PID: the runtime and its exports are the ADRC; the PID "
          "baseline has no export");
    variant = v[0];
    gains = tuned.by_variant.at(v[0]);
    out.source = flags.gains;
    out.input_files.push_back({"the --gains file", flags.gains});
    if (flags.config.empty()) {
      if (!extra.best_config)
        throw ConfigError(flags.gains +
                          ": best_config: missing, so give the scenario with --config");
      config = LoadConfigText(*extra.best_config, flags.gains + ": best_config",
                              std::filesystem::path(flags.gains).parent_path(), flags.sets);
    }
  }
  if (!config) {
    config = LoadConfigFile(flags.config, flags.sets);
    if (out.source.empty()) out.source = flags.config;
  }
  for (const NamedPath& p : config->input_files) out.input_files.push_back(p);
  out.scenario = config->scenario;
  if (variant) GainSpace(*variant, GainSpaceOptions{}).Apply(gains, &out.scenario);
  if (out.scenario.controller.type != ControllerOptions::Type::kAdrc)
    throw ConfigError((flags.config.empty() ? flags.gains : flags.config) +
                      ": controller.type: the runtime and its exports are the ADRC controller");
  out.variant = ObserverName(out.scenario.controller.adrc.observer);
  try {
    const Simulator sim(out.scenario);
    out.params = AdrcRuntimeParams(out.scenario, {sim.design(0), sim.design(1), sim.design(2)});
  } catch (const std::invalid_argument& e) {
    throw ConfigError(out.source + ": " + e.what());
  }
  return out;
}

}  // namespace usvtune
