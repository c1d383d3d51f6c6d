// Reads a controller file (controller_json_writer.h) back into the
// runtime's parameters, strictly: a wrong "kind" or "version", an unknown
// or missing key, a wrong type, an array of the wrong size or parameters
// that runtime::ValidateParams rejects are ConfigErrors naming the file and
// the JSON path, e.g.
//
//   ctl.json: channels[1].observer.L: has 3 entries, expected n = 4
#pragma once

#include <string>
#include <string_view>

#include "runtime/adrc_params.h"

namespace usvtune {

struct ControllerFile {
  runtime::AdrcParams<double> params;
  std::string source, variant;  // as written by the export
};

ControllerFile LoadControllerFile(const std::string& path);
ControllerFile ReadControllerText(std::string_view text, const std::string& source);

}  // namespace usvtune
