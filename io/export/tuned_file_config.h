// What `export` and `replay --gains` take from a `usvtune tune --out` file
// besides its gains (io/tuning/tuned_gains_reader.h): the best variant's
// name and its ready-to-run "best_config", the scenario the gains were
// tuned on (io/tuning/tune_results_writer.h). Either may be absent (an
// interrupted tune, a hand-written gains file).
#pragma once

#include <optional>
#include <string>

namespace usvtune {

struct TunedFileConfig {
  std::optional<std::string> best;         // "best": {"observer": …}
  std::optional<std::string> best_config;  // its JSON text
  // A top-level "kind" (a tune results file has none; a controller file of
  // usvtune export has "usvtune.controller"), so that a file of the wrong
  // kind is named as such.
  std::optional<std::string> kind;
};

// Throws ConfigError when the file cannot be read or is not JSON, or when
// "best" / "best_config" have the wrong type.
TunedFileConfig LoadTunedFileConfig(const std::string& path);

}  // namespace usvtune
