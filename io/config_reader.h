// Reads a JSON config (schema: docs/config_reference.md) into a Scenario,
// strictly: an unknown key, a wrong type, a value out of range, an array of
// the wrong length or an unknown enum value is a ConfigError whose message
// starts with the file name and names the JSON path, e.g.
//
//   paper.json: controller.omega0: -3 must be > 0
//
// The core never sees JSON; this is the only place where config text
// becomes the plain structs of core/sim/scenario.h.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/sim/scenario.h"
#include "io/config_overrides.h"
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

// The whole text of a JSON input file; `kind` names it in messages
// ("<path>: cannot open the hull file: No such file or directory",
// "<path>: is a directory, not a config file"). Throws ConfigError.
std::string ReadConfigFileText(const std::string& path, std::string_view kind = "config");

// A file name given under `path` (a --set target) resolves against `dir`
// instead of the config file's folder: a name typed on the command line
// means what it means in the shell, one written in a file stays relative
// to that file. The last anchor that contains a value wins.
struct PathAnchor {
  JsonPath path;
  std::filesystem::path dir;
};

// Reads `path`, applies the `--set` assignments (config_overrides.h) and
// validates. Relative paths inside the config (controller.input_csv) are
// resolved against the config file's directory, those given by --set
// against the working directory. Throws ConfigError.
LoadedConfig LoadConfigFile(const std::string& path, std::span<const std::string> overrides = {});

// The same for config text; `source` names it in messages and `base_dir`
// anchors relative paths.
LoadedConfig LoadConfigText(std::string_view text, const std::string& source,
                            const std::filesystem::path& base_dir,
                            std::span<const std::string> overrides = {});

// Validates an already parsed (and overridden) document.
LoadedConfig ReadConfig(const nlohmann::json& document, const std::string& source,
                        const std::filesystem::path& base_dir,
                        std::span<const PathAnchor> anchors = {});

// The anchors of command-line --set assignments: the working directory.
std::vector<PathAnchor> CommandLineAnchors(std::span<const ConfigOverride> overrides);

}  // namespace usvtune
