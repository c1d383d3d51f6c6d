// The text of `usvtune export --format F` (and usvtune.export in Python):
// one of the four writers of this folder, chosen by name.
#pragma once

#include <string>

#include "io/export/export_info.h"
#include "runtime/adrc_params.h"

namespace usvtune {

inline constexpr const char* kExportFormats[] = {"json", "c-header", "ros2-yaml", "matlab"};
inline constexpr const char* kDefaultRos2NodeName = "usvtune_controller";

// Throws ConfigError naming --format / --node-name when the format is
// unknown or, for ros2-yaml, the node name is not a ROS 2 one.
void CheckExportFormat(const std::string& format, const std::string& node_name);

// The file's text; checks as CheckExportFormat first.
std::string ExportText(const runtime::AdrcParams<double>& params, const ExportInfo& info,
                       const std::string& format, const std::string& node_name);

}  // namespace usvtune
