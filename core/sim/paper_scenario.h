// The paper's §5 scenario as a Scenario value (configs/paper.json holds the
// same settings; a test keeps the two equal). Benchmarks and tests build on
// it without reading files.
#pragma once

#include "core/sim/scenario.h"

namespace usvtune {

// Preset `paper`, plant masses ×1.2, eq. (36) disturbance
// d = [3 sin t, 3 sin(t − π/3), sin t + 3], eq. (35) reference, no noise,
// the given observer at ω0 = 10, ωc = 2, ωd = 1, Ts = 0.01 s, T = 100 s.
Scenario PaperScenario(ObserverKind observer = ObserverKind::kHeso);

}  // namespace usvtune
