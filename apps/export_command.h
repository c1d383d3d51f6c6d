// `usvtune export`: the designed discrete controller of a tuned variant or
// a config (SPEC §14) as a file for a deployment: the runtime's controller
// file (json), a C header, a ROS 2 parameter file or a MATLAB script
// (docs/runtime.md, "Export files"; docs/cli_reference.md).
#pragma once

#include <optional>
#include <string>

#include "apps/controller_source.h"
#include "apps/subcommand.h"
#include "io/export/export_format.h"

namespace usvtune::cli {

struct ExportFlags {
  ControllerSourceFlags source;  // --gains / --config, --variant, --set
  std::string format;            // json | c-header | ros2-yaml | matlab
  std::string out;
  std::string node_name = kDefaultRos2NodeName;  // ros2-yaml
  std::string hull;                              // --hull hull.json
  std::optional<double> rigid_mass, rigid_inertia;
  bool quiet = false;
};

Subcommand AddExportCommand(CLI::App& parent);
int RunExport(const ExportFlags& flags);

}  // namespace usvtune::cli
