// Reads a JSON config (schema: docs/config_reference.md) into a Scenario,
// strictly: an unknown key, a wrong type, a value out of range, an array of
// the wrong length or an unknown enum value is a ConfigError whose message
// starts with the file name and names the JSON path, e.g.
//
//   paper.json: controller.omega0: -3 must be > 0
//
// The core never sees JSON; this is the only place where config text
// becomes the plain structs of core/scenario.h.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.h"
#include "io/json_path.h"
#include "io/output_paths.h"

namespace usvtune {

struct LoadedConfig {
  Scenario scenario;
  double steady_start = 0.0;  // start of the steady window for max |e| [s]
  // The config as it will run: every key, defaults filled in, each value
  // in its canonical form (per-channel arrays, absolute input_csv path).
  // Reading it back gives the same Scenario.
  nlohmann::json resolved;
  // Every file read: the config itself (LoadConfigFile) and the files it
  // names, each with its JSON path, so that no output may replace one.
  std::vector<NamedPath> input_files;
};

// The whole text of a config file; ConfigError when it is a directory or
// cannot be opened.
std::string ReadConfigFileText(const std::string& path);

// Reads `path`, applies the `--set` assignments (config_overrides.h) and
// validates. Relative paths inside the config (controller.input_csv) are
// resolved against the config file's directory. Throws ConfigError.
LoadedConfig LoadConfigFile(const std::string& path, std::span<const std::string> overrides = {});

// The same for config text; `source` names it in messages and `base_dir`
// anchors relative paths.
LoadedConfig LoadConfigText(std::string_view text, const std::string& source,
                            const std::filesystem::path& base_dir,
                            std::span<const std::string> overrides = {});

// Validates an already parsed (and overridden) document.
LoadedConfig ReadConfig(const nlohmann::json& document, const std::string& source,
                        const std::filesystem::path& base_dir);

}  // namespace usvtune
