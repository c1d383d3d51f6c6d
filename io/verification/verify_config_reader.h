// Reads a verify config: a scenario config (io/config_reader.h) plus a
// top-level "uncertainty" section (equations.md §17.1), read as strictly as
// the rest ("<file>: uncertainty.<path>: <value> <rule>"):
//
//   "uncertainty": {
//     "samples": N (1 … kMaxSamples), "seed": n,
//     "controller_model": "nominal" | "drawn",
//     "hull": "hull.json",   identify's output, relative to the config
//     "plant_scale" | "disturbance_amplitude" | "disturbance_frequency" |
//     "disturbance_direction" | "wave_height" | "noise_level" | "b0":
//        {"type": "uniform", "range": [lo, hi]} | {"type": "normal", "mean": m, "std": s}
//   }
//
// Each distribution is optional (absent: that quantity is unchanged). The
// tuned gains of a `usvtune tune --out` file, if given, replace the
// controller's ω0, ωc (and ωd) for its observer, or for `variant`.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/uncertainty.h"
#include "core/sim/gains.h"
#include "io/config_reader.h"
#include "io/json_reader.h"

namespace usvtune {

inline constexpr long long kMaxSamples = 100000;  // runs of one campaign

struct VerifyConfigOptions {
  const TunedGains* tuned = nullptr;   // --gains
  std::optional<std::string> variant;  // --variant: the observer to verify
  std::optional<long long> samples;    // --samples: in place of uncertainty.samples
};

struct VerifyConfig {
  LoadedConfig scenario;  // the base scenario, gains applied; its resolved form
  UncertaintySpec uncertainty;
  nlohmann::json resolved_uncertainty;  // defaults filled in, the hull as an absolute path
  std::vector<NamedPath> input_files;   // the config, the hull and what the scenario reads
};

// An "uncertainty" object read on its own (a tune config's
// tune.uncertainty too): the messages name `node`'s path; a relative hull
// path resolves against `base_dir`. Throws ConfigError.
struct UncertaintySection {
  UncertaintySpec spec;
  nlohmann::json resolved;
  std::vector<NamedPath> input_files;  // the hull file, if any
};
UncertaintySection ReadUncertaintySection(const JsonReader& reader, const JsonNode& node,
                                          const std::filesystem::path& base_dir);

// Throws ConfigError.
VerifyConfig LoadVerifyConfigFile(const std::string& path, const VerifyConfigOptions& options = {});
VerifyConfig LoadVerifyConfigText(std::string_view text, const std::string& source,
                                  const std::filesystem::path& base_dir,
                                  const VerifyConfigOptions& options = {});

// The config that reruns `draw` with `simulate -c`: the base's resolved
// config with the draw's hulls, disturbances, noise and b0 written in.
nlohmann::json DrawnScenarioConfig(const LoadedConfig& base, const Scenario& draw);

}  // namespace usvtune
