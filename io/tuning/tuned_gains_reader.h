// Reads the gains out of the results file that `usvtune tune --out` writes
// (io/tuning/tune_results_writer.h): for each entry of "variants", its "observer" and
// "gains" {"omega0": [3], "omegac": [3], "omegad": [3] (HESO/NHESO only)},
// or for "observer": "PID" {"omegac": [3], "omegaf": [3]}.
// The rest of the file (costs, breakdowns, best_config, …) is ignored, so
// that a results file from a newer tune still reads. Errors are
// ConfigErrors naming the file and the JSON path, e.g.
//
//   tuned.json: variants[2].gains.omega0: "x" must be a number > 0 or an array of 3 numbers
#pragma once

#include <string>
#include <string_view>

#include "core/estimation/eso_design.h"
#include "core/sim/gains.h"

namespace usvtune {

// Throws ConfigError when the file is missing, is not JSON, or lacks the
// keys above; an observer listed twice is an error too.
TunedGains LoadTunedGainsFile(const std::string& path);
TunedGains ReadTunedGainsText(std::string_view text, const std::string& source);

}  // namespace usvtune
