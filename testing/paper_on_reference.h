// The paper scenario (configs/paper.json: masses ×1.2, eq. (36)
// disturbance) started on the reference instead of the 10 m sway offset:
// from the offset GESO, NGESO and NHESO leave the error bound within 2 s at
// the shipped gains (paper_closed_loop_test), so tests that compare the
// variants over a whole run start here.
#pragma once

#include "core/model/reference.h"
#include "core/sim/paper_scenario.h"

namespace usvtune::testing {

inline Scenario PaperScenarioOnReference(ObserverKind kind) {
  Scenario s = PaperScenario(kind);
  s.sim.initial_state << 0.0, 10.0, Reference::kPaperHeading, 0.5, 0.0, 0.0;
  return s;
}

}  // namespace usvtune::testing
