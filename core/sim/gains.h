// The gains of one controller variant (equations.md §12): for ADRC the
// observer bandwidth ω0, controller bandwidth ωc and, for HESO/NHESO, the
// embedded frequency ωd; for the PID (§15) ωc (15.4) and the derivative
// filter bandwidth ωf; per channel (x, y, ψ). What a tune finds and a bench or a
// simulation applies; the search over them is optimizers/tuning/gain_space.h.
#pragma once

#include <array>
#include <map>
#include <string>

#include "core/sim/controller_variant.h"

namespace usvtune {

struct Gains {
  std::array<double, 3> omega0{}, omegac{}, omegad{};  // per channel [rad/s]
  std::array<double, 3> omegaf{};                      // PID only [rad/s]
};

// Gains per variant with where they came from (a `usvtune tune --out`
// file, for messages).
struct TunedGains {
  std::string source;
  std::map<ControllerVariant, Gains> by_variant;
  std::map<ControllerVariant, bool> has_omegad;
};

}  // namespace usvtune
