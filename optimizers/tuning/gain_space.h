// The decision vector of the search (equations.md §12): log10 ω0, log10 ωc and, for
// HESO/NHESO, log10 ωd, either one set shared by the three channels or one
// set per channel (x, y, ψ in that order). For the PID baseline (§15) the
// set is log10 ωc (15.4) and log10 ωf, the derivative filter bandwidth.
// Searching in log scale makes a factor of two the same step at ω0 = 2 and
// at ω0 = 50.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/estimation/eso_design.h"
#include "core/sim/controller_variant.h"
#include "core/sim/gains.h"
#include "core/sim/scenario.h"

namespace usvtune {

struct GainBounds {
  double lo = 1.0, hi = 100.0;  // [rad/s]
};

struct GainSpaceOptions {
  bool per_channel = false;
  GainBounds omega0{1.0, 100.0};   // observer bandwidth [rad/s]
  GainBounds omegac{0.1, 10.0};    // controller bandwidth, ADRC and PID [rad/s]
  GainBounds omegad{0.1, 10.0};    // embedded frequency, HESO/NHESO [rad/s]
  GainBounds omegaf{1.0, 1000.0};  // PID derivative filter [rad/s]

  bool IsValid(std::string* error) const;
};

// One entry of a set: the gain's name ("omega0", "omegac", "omegad",
// "omegaf", the tune.bounds key) and its search bounds.
struct GainEntry {
  const char* name;
  GainBounds bounds;
};

class GainSpace {
 public:
  GainSpace(ControllerVariant variant, const GainSpaceOptions& options);

  int dimension() const { return set_size() * (options_.per_channel ? 3 : 1); }
  bool has_omegad() const { return variant_.has_omegad(); }
  ControllerVariant variant() const { return variant_; }
  const GainSpaceOptions& options() const { return options_; }
  // The entries of one set, in the decision vector's order.
  int set_size() const { return static_cast<int>(entries_.size()); }
  const std::vector<GainEntry>& entries() const { return entries_; }
  std::vector<double> lower() const;
  std::vector<double> upper() const;

  Gains Decode(const std::vector<double>& x) const;
  // The entries of `g` (its ω0, ωc, ωd or ωc, ωf), clamped into the bounds.
  std::vector<double> Encode(const Gains& g) const;
  // The same for the ADRC gains of `adrc` (its first ωd per channel).
  std::vector<double> Encode(const AdrcOptions& adrc) const;
  // Writes the variant and the gains into a scenario's controller: an ADRC
  // variant makes it an ADRC controller, the PID a PID by bandwidth (15.4)
  // with the default tracking time; the mapping, feedforward and limits
  // are kept.
  void Apply(const Gains& g, Scenario* scenario) const;

 private:
  ControllerVariant variant_;
  GainSpaceOptions options_;
  std::vector<GainEntry> entries_;
};

// The gains a scenario's controller holds, as the start of a search of
// `variant`: the ADRC ω0, ωc and first ωd per channel (1 rad/s if none),
// and the PID's ωc and ωf (ωc of (15.4); explicit Kp, Ki, Kd are not a
// point of the space and give the PidOptions defaults' ωc).
Gains ControllerGains(const ControllerOptions& controller, ControllerVariant variant);

}  // namespace usvtune
