// The scenario's ADRC as the embeddable runtime's parameter set (SPEC §14,
// docs/runtime.md): the Eigen designs of equations.md §8 copied into the
// runtime's fixed arrays, with Kp = ωc², Kd = 2 ωc (eq. (21)), b0, the
// nominal masses, the mapping and the limits. What the simulator runs and
// what an export writes are this one struct.
#pragma once

#include <array>

#include "core/estimation/eso_design.h"
#include "core/sim/scenario.h"
#include "runtime/adrc_params.h"

namespace usvtune {

// `designs[i]`: channel i's discrete observer, as DesignDiscreteEso gives it
// for s.controller.adrc. The result passes runtime::ValidateParams for any
// valid scenario.
runtime::AdrcParams<double> AdrcRuntimeParams(const Scenario& s,
                                              const std::array<DiscreteEso<double>, 3>& designs);

}  // namespace usvtune
