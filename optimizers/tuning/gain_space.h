// The decision vector of the search (equations.md §12): log10 ω0, log10 ωc and, for
// HESO/NHESO, log10 ωd, either one set shared by the three channels or one
// set per channel (x, y, ψ in that order). Searching in log scale makes a
// factor of two the same step at ω0 = 2 and at ω0 = 50.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/estimation/eso_design.h"
#include "core/sim/gains.h"
#include "core/sim/scenario.h"

namespace usvtune {

struct GainBounds {
  double lo = 1.0, hi = 100.0;  // [rad/s]
};

struct GainSpaceOptions {
  bool per_channel = false;
  GainBounds omega0{1.0, 100.0};  // observer bandwidth [rad/s]
  GainBounds omegac{0.1, 10.0};   // controller bandwidth [rad/s]
  GainBounds omegad{0.1, 10.0};   // embedded frequency, HESO/NHESO [rad/s]

  bool IsValid(std::string* error) const;
};

class GainSpace {
 public:
  GainSpace(ObserverKind variant, const GainSpaceOptions& options);

  int dimension() const { return per_set_ * (options_.per_channel ? 3 : 1); }
  bool has_omegad() const { return per_set_ == 3; }
  const GainSpaceOptions& options() const { return options_; }
  std::vector<double> lower() const;
  std::vector<double> upper() const;

  Gains Decode(const std::vector<double>& x) const;
  // The gains of `adrc` (its first ωd per channel), clamped into the bounds.
  std::vector<double> Encode(const AdrcOptions& adrc) const;
  // Writes the variant and the gains into a scenario's controller.
  void Apply(const Gains& g, Scenario* scenario) const;

 private:
  ObserverKind variant_;
  GainSpaceOptions options_;
  int per_set_;
};

}  // namespace usvtune
