// What every export writer is given besides the controller: where it came
// from (for the header comment / "source" key) and, optionally, the hull.
#pragma once

#include <optional>
#include <string>

#include "io/export/hull_coefficients.h"

namespace usvtune {

struct ExportInfo {
  std::string source;   // the --gains or --config file
  std::string variant;  // the observer variant exported ("HESO", …)
  std::optional<HullExport> hull;
  std::string hull_source;  // the --hull file
};

}  // namespace usvtune
