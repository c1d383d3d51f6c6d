// The parts of `usvtune identify` that usvtune.identify shares (one copy
// for the CLI and the Python module): the logs read with the ident config's
// column options, and the table of the fit (equations.md §13). The fit
// itself, IdentifyHull, is in the solver (no io target reaches Ceres).
#pragma once

#include <string>
#include <vector>

#include "io/identification/ident_config_reader.h"
#include "io/identification/identification_log_reader.h"
#include "optimizers/identification/hull_identification.h"

namespace usvtune {

// Each path read with config.log; throws CsvError naming the file and line.
std::vector<IdentificationLog> ReadIdentificationLogs(const std::vector<std::string>& paths,
                                                      const IdentConfig& config);

// The CLI's stdout table: θ with std and 95 % interval, the bias, the noise
// std and NRMSE per channel, the Ceres brief report, the warnings.
std::string IdentificationTable(const HullIdentificationResult& result,
                                const std::vector<IdentificationLog>& logs);

}  // namespace usvtune
