// `usvtune export --format matlab`: a MATLAB / Simulink script building the
// same observer per channel as the runtime runs (SPEC §6, docs/runtime.md
// "MATLAB script"):
//   ctrl.Ts, ctrl.mapping, and for c in x, y, psi:
//   ctrl.c.Ad (n × n), ctrl.c.Bd (n × 1), ctrl.c.L (n × 1), ctrl.c.C (1 × n),
//   ctrl.c.form, ctrl.c.kp, kd, b0, feedforward, mass, saturate, tau_max,
//   rate_limit, tau_rate_max, and the indices p_index, v_index, f_index,
//   output_index 1-based (MATLAB's), integral.
// Numbers in shortest round-trip text. With --hull, ctrl.hull.vrx.* and
// ctrl.hull.fossen.{M, D_linear, D_quadratic} (3 × 3 diagonal matrices).
#pragma once

#include <string>

#include "io/export/export_info.h"
#include "runtime/adrc_params.h"

namespace usvtune {

std::string ControllerMatlabText(const runtime::AdrcParams<double>& p, const ExportInfo& info);

}  // namespace usvtune
