#include "io/export/export_format.h"

#include "io/config_reader.h"
#include "io/export/c_header_writer.h"
#include "io/export/controller_json_writer.h"
#include "io/export/matlab_writer.h"
#include "io/export/ros2_yaml_writer.h"

namespace usvtune {

void CheckExportFormat(const std::string& format, const std::string& node_name) {
  bool known = false;
  for (const char* f : kExportFormats) known |= format == f;
  if (!known)
    throw ConfigError("--format " + format +
                      ": unknown format; expected json, c-header, ros2-yaml or matlab");
  if (format == "ros2-yaml" && !IsRos2NodeName(node_name))
    throw ConfigError("--node-name " + node_name +
                      ": must be a ROS 2 node name (letters, digits, _; not starting with a "
                      "digit)");
}

std::string ExportText(const runtime::AdrcParams<double>& params, const ExportInfo& info,
                       const std::string& format, const std::string& node_name) {
  CheckExportFormat(format, node_name);
  if (format == "json") return ControllerJsonText(params, info);
  if (format == "c-header") return ControllerCHeaderText(params, info);
  if (format == "ros2-yaml") return ControllerRos2YamlText(params, info, node_name);
  return ControllerMatlabText(params, info);
}

}  // namespace usvtune
