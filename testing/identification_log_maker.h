// Seeded identification logs made in-process (no files): an open-loop
// multisine experiment on a hull through the core simulator (equations.md §8 open
// loop, τ held over each period), then Gaussian noise on the chosen
// channels. Shared by the identification tests and benchmark, so it uses
// no GoogleTest.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/model/random.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "optimizers/identification/identification_data.h"

namespace usvtune::testing {

struct ExperimentSpec {
  HullParams hull = Cybership2Hull();
  double T = 60.0;  // [s]
  double Ts = 0.1;  // [s]
  // Multisine per DOF (core/control/open_loop_input.h): mean and RMS force.
  Eigen::Vector3d offset{0.5, 0.0, 0.0};
  Eigen::Vector3d amplitude{1.0, 2.0, 0.5};
  double omega_min = 0.05, omega_max = 1.0;  // [rad/s]
  std::uint64_t excitation_seed = 1;
  std::array<double, kIdentChannels> noise{};  // σ per channel [m, m, rad, m/s, m/s, rad/s]
  std::uint64_t noise_seed = 1;
  std::array<bool, kIdentChannels> measured{true, true, true, true, true, true};
};

// The equations.md §13 test noise: σ = 0.01 m, 0.001 rad, 0.005 m/s, 0.001 rad/s.
inline std::array<double, kIdentChannels> IssueNoise() {
  return {0.01, 0.01, 0.001, 0.005, 0.005, 0.001};
}

inline IdentificationLog MakeExperimentLog(const ExperimentSpec& spec,
                                           const std::string& name = "experiment") {
  Scenario s;
  s.nominal = s.plant = spec.hull;
  s.controller.type = ControllerOptions::Type::kOpenLoop;
  ExcitationOptions& e = s.controller.open_loop.excitation;
  e.offset = spec.offset;
  e.amplitude = spec.amplitude;
  e.omega_min = spec.omega_min;
  e.omega_max = spec.omega_max;
  e.seed = spec.excitation_seed;
  s.sim.T = spec.T;
  s.sim.Ts = spec.Ts;
  s.sim.substeps = 1;
  const Simulator sim(s);
  IdentificationLog log;
  log.name = name;
  log.measured = spec.measured;
  Rng rng(spec.noise_seed);
  const RunStatus st = sim.Run([&](const StepSample& smp) {
    log.t.push_back(smp.t);
    log.tau_b.push_back(smp.tau_b);
    Vec6d z = smp.x;
    for (int c = 0; c < kIdentChannels; ++c) z[c] += spec.noise[c] * rng.Normal();
    log.z.push_back(z);
  });
  if (!st.stable) throw std::runtime_error("MakeExperimentLog: the experiment diverged");
  return log;
}

}  // namespace usvtune::testing
