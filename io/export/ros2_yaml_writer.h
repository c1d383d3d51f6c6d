// `usvtune export --format ros2-yaml`: a ROS 2 parameter file,
//   <node_name>:
//     ros__parameters:
//       Ts: 0.01
//       mapping: rotated
//       x.observer.form: current
//       x.observer.Ad: [row-major n × n]
//       …
// one flat key per runtime parameter (docs/runtime.md, "ROS 2 parameters",
// lists them all), channels x, y, psi. Doubles always carry a '.' or an
// exponent, so that ROS 2 types them as double and not integer; indices
// are 0-based as in the runtime. With --hull, hull.vrx.* and hull.fossen.*.
#pragma once

#include <string>

#include "io/export/export_info.h"
#include "runtime/adrc_params.h"

namespace usvtune {

std::string ControllerRos2YamlText(const runtime::AdrcParams<double>& p, const ExportInfo& info,
                                   const std::string& node_name = "usvtune_controller");

// Whether `name` is a ROS 2 node name: [A-Za-z_][A-Za-z0-9_]*.
bool IsRos2NodeName(const std::string& name);

}  // namespace usvtune
