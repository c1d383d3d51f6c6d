// The controller file (`usvtune export --format json`, docs/runtime.md
// "Controller file"): the runtime's whole parameter set (SPEC §14), each
// number in its shortest round-trip text, so that reading it back
// (controller_file_reader.h) gives the same doubles bit for bit.
//
//   {"kind": "usvtune.controller", "version": 1, "source": …, "variant": …,
//    "Ts": …, "mapping": "rotated"|"diagonal",
//    "channels": [{"name": "x", "observer": {"form", "n", "Ad" (n × n rows),
//                  "Bd" [n], "L" [n], "output_index", "p_index", "v_index",
//                  "f_index", "integral"}, "kp", "kd", "b0", "feedforward",
//                  "mass", "saturate", "tau_max", "rate_limit",
//                  "tau_rate_max"}, … y, psi],
//    "hull": {…} (with --hull)}
#pragma once

#include <string>

#include "io/export/export_info.h"
#include "runtime/adrc_params.h"

namespace usvtune {

inline constexpr const char* kControllerFileKind = "usvtune.controller";
inline constexpr int kControllerFileVersion = 1;

std::string ControllerJsonText(const runtime::AdrcParams<double>& p, const ExportInfo& info);

}  // namespace usvtune
