// The ADRC gains of one observer variant (equations.md §12): observer
// bandwidth ω0, controller bandwidth ωc and, for HESO/NHESO, the embedded
// frequency ωd, per channel (x, y, ψ). What a tune finds and a bench or a
// simulation applies; the search over them is optimizers/tuning/gain_space.h.
#pragma once

#include <array>
#include <map>
#include <string>

#include "core/estimation/eso_design.h"

namespace usvtune {

struct Gains {
  std::array<double, 3> omega0{}, omegac{}, omegad{};  // per channel [rad/s]
};

// Gains per variant with where they came from (a `usvtune tune --out`
// file, for messages).
struct TunedGains {
  std::string source;
  std::map<ObserverKind, Gains> by_variant;
  std::map<ObserverKind, bool> has_omegad;
};

}  // namespace usvtune
