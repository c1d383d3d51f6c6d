// Uncertainty of a scenario for a Monte Carlo campaign (equations.md §17.1):
// the identified hull with its covariance, and seeded scale factors on the
// plant, the disturbances, the noise and the controller's b0. Draw i of a
// campaign is a Scenario built from the base and numbers taken from streams
// seeded by (seed, i) alone, one sub-stream per quantity, so a draw is the
// same for any N and thread count, and adding a distribution does not shift
// the numbers of the others.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/hull_draws.h"
#include "core/sim/scenario.h"

namespace usvtune {

// uniform: on [a, b]; normal: mean a, standard deviation b.
struct Distribution {
  enum class Kind { kUniform, kNormal };
  Kind kind = Kind::kUniform;
  double a = 1.0, b = 1.0;

  double Mean() const;
  double Variance() const;
  // Finite parameters, a ≤ b (uniform) or b ≥ 0 (normal); with `positive`,
  // a uniform must also have a > 0. `name` prefixes the message.
  bool IsValid(const std::string& name, bool positive, std::string* error) const;
};

struct UncertaintySpec {
  // Whether the controller's model M̂ stays at the identified mean θ̂
  // (kNominal, equations.md §17) or takes the drawn plant too (kDrawn).
  enum class ControllerModel { kNominal, kDrawn };

  // The plant's θ ~ N(θ̂, Σ), times the base's plant/nominal ratio per
  // parameter (a config's vessel.plant_scale stays applied).
  std::optional<HullDistribution> hull;
  std::optional<Distribution> plant_scale;            // × every mass and damping of the plant
  std::optional<Distribution> disturbance_amplitude;  // × every disturbance force
  std::optional<Distribution> disturbance_frequency;  // × sinusoid ω and wave peak frequency
  std::optional<Distribution> disturbance_direction;  // + wind and wave direction [rad]
  std::optional<Distribution> wave_height;            // × wave H_s (the sea state)
  std::optional<Distribution> noise_level;            // × measurement noise std
  std::optional<Distribution> b0;                     // × the controller's b0
  std::uint64_t seed = 1;
  long samples = 100;  // N
  ControllerModel controller_model = ControllerModel::kNominal;

  // The message names the field ("plant_scale: …", "hull.covariance: …").
  bool IsValid(std::string* error) const;
};

// Draws 0 … samples − 1 of `base`. Each run also gets its own noise and wave
// seeds from (seed, i), so the noise and the sea are realised anew per
// draw. A draw of a scale factor ≤ 0 (a normal's tail) is redrawn, like a
// non-physical hull; `rejected` (if not null) gets the count of both.
// Throws std::invalid_argument when the spec is invalid, when more than half
// of the hull draws were rejected (equations.md §17) or when a drawn
// scenario is not valid.
std::vector<Scenario> DrawScenarios(const Scenario& base, const UncertaintySpec& spec,
                                    long* rejected);

// Draw `index` alone (what DrawScenarios puts at `index`).
Scenario DrawScenario(const Scenario& base, const UncertaintySpec& spec, std::uint64_t index,
                      long* rejected);

}  // namespace usvtune
