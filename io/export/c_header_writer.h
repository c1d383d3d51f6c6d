// `usvtune export --format c-header`: the controller as a `static const
// usvtune_rt_params` initialiser for the C API (runtime/usvtune_runtime.h),
// for firmware that cannot parse files. Doubles have 17 significant
// digits, so the compiler reads back the exported doubles exactly. The
// initialiser uses C99 designated initialisers in declaration order (valid
// C++20 too). With --hull, a `usvtune_hull_coefficients` struct follows
// (docs/runtime.md, "Hull coefficients").
#pragma once

#include <string>

#include "io/export/export_info.h"
#include "runtime/adrc_params.h"

namespace usvtune {

// `name`: the C identifier of the parameter struct (and, upper-cased, of
// the include guard).
std::string ControllerCHeaderText(const runtime::AdrcParams<double>& p, const ExportInfo& info,
                                  const std::string& name = "usvtune_controller_params");

}  // namespace usvtune
