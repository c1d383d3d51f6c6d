#include "core/sim/paper_scenario.h"

#include <numbers>

namespace usvtune {

Scenario PaperScenario(ObserverKind observer) {
  Scenario s;
  s.nominal = PaperHull();
  s.plant = PaperHull();
  s.plant.m11 *= 1.2;
  s.plant.m22 *= 1.2;
  s.plant.m33 *= 1.2;
  SinusoidDisturbance sine;
  sine.amplitude = {3.0, 3.0, 1.0};
  sine.omega = {1.0, 1.0, 1.0};
  sine.phase = {0.0, -std::numbers::pi / 3.0, 0.0};
  s.disturbances = {sine, BiasDisturbance{{0.0, 0.0, 3.0}}};
  s.reference.type = ReferenceOptions::Type::kPaper;
  s.controller.adrc.observer = observer;
  s.controller.adrc.omega0 = {10.0, 10.0, 10.0};
  s.controller.adrc.omegac = {2.0, 2.0, 2.0};
  s.controller.adrc.omegad = {{{1.0}, {1.0}, {1.0}}};
  s.sim.T = 100.0;
  s.sim.Ts = 0.01;
  s.sim.substeps = 1;
  return s;
}

}  // namespace usvtune
