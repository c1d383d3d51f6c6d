#include "optimizers/tuning/gain_space.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace usvtune {
namespace {

// The value of entry `name` of channel c in g.
double& At(Gains& g, const char* name, int c) {
  const std::string n = name;
  if (n == "omega0") return g.omega0[c];
  if (n == "omegac") return g.omegac[c];
  if (n == "omegad") return g.omegad[c];
  return g.omegaf[c];
}

}  // namespace

bool GainSpaceOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  auto check = [&](const char* name, const GainBounds& b) {
    if (!why.str().empty()) return;
    if (!(b.lo > 0.0 && std::isfinite(b.hi)))
      why << name << ": bounds [" << b.lo << ", " << b.hi << "] must be > 0 and finite";
    else if (!(b.lo < b.hi))
      why << name << ": lower bound " << b.lo << " must be < upper bound " << b.hi;
  };
  check("omega0", omega0);
  check("omegac", omegac);
  check("omegad", omegad);
  check("omegaf", omegaf);
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

GainSpace::GainSpace(ControllerVariant variant, const GainSpaceOptions& options)
    : variant_(variant), options_(options) {
  if (variant.is_pid()) {
    entries_ = {{"omegac", options.omegac}, {"omegaf", options.omegaf}};
  } else {
    entries_ = {{"omega0", options.omega0}, {"omegac", options.omegac}};
    if (variant.has_omegad()) entries_.push_back({"omegad", options.omegad});
  }
}

std::vector<double> GainSpace::lower() const {
  std::vector<double> v;
  for (int c = 0; c < (options_.per_channel ? 3 : 1); ++c)
    for (const GainEntry& e : entries_) v.push_back(std::log10(e.bounds.lo));
  return v;
}

std::vector<double> GainSpace::upper() const {
  std::vector<double> v;
  for (int c = 0; c < (options_.per_channel ? 3 : 1); ++c)
    for (const GainEntry& e : entries_) v.push_back(std::log10(e.bounds.hi));
  return v;
}

Gains GainSpace::Decode(const std::vector<double>& x) const {
  Gains g;
  // Entries the variant does not search keep a neutral 1 rad/s (ωd of a
  // variant without it, ω0 and ωd of the PID): never applied.
  g.omega0.fill(1.0);
  g.omegad.fill(1.0);
  g.omegaf.fill(1.0);
  for (int c = 0; c < 3; ++c) {
    const int base = options_.per_channel ? c * set_size() : 0;
    for (int k = 0; k < set_size(); ++k) At(g, entries_[k].name, c) = std::pow(10.0, x[base + k]);
  }
  return g;
}

std::vector<double> GainSpace::Encode(const Gains& start) const {
  const std::vector<double> lo = lower(), hi = upper();
  Gains g = start;
  std::vector<double> x;
  for (int c = 0; c < (options_.per_channel ? 3 : 1); ++c)
    for (const GainEntry& e : entries_) x.push_back(std::log10(At(g, e.name, c)));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  return x;
}

std::vector<double> GainSpace::Encode(const AdrcOptions& adrc) const {
  ControllerOptions c;
  c.adrc = adrc;
  return Encode(ControllerGains(c, ControllerVariant::Adrc(adrc.observer)));
}

void GainSpace::Apply(const Gains& g, Scenario* scenario) const {
  ControllerOptions& ctl = scenario->controller;
  if (variant_.is_pid()) {
    ctl.type = ControllerOptions::Type::kPid;
    ctl.pid.omegac = g.omegac;
    ctl.pid.omegaf = g.omegaf;
    ctl.pid.gains.reset();  // (15.4) from ωc
    ctl.pid.tt.reset();     // √(Kd/Ki) of the new gains
    return;
  }
  ctl.type = ControllerOptions::Type::kAdrc;
  AdrcOptions& o = ctl.adrc;
  o.observer = variant_.observer();
  o.omega0 = g.omega0;
  o.omegac = g.omegac;
  if (has_omegad())
    for (int c = 0; c < 3; ++c) o.omegad[c] = {g.omegad[c]};
}

Gains ControllerGains(const ControllerOptions& controller, ControllerVariant variant) {
  Gains g;
  g.omega0.fill(1.0);
  g.omegad.fill(1.0);
  g.omegaf.fill(1.0);
  if (variant.is_pid()) {
    const PidOptions p = controller.pid.gains ? PidOptions{} : controller.pid;
    g.omegac = p.omegac;
    g.omegaf = controller.pid.omegaf;
    return g;
  }
  const AdrcOptions& a = controller.adrc;
  g.omega0 = a.omega0;
  g.omegac = a.omegac;
  for (int c = 0; c < 3; ++c) g.omegad[c] = a.omegad[c].empty() ? 1.0 : a.omegad[c][0];
  return g;
}

}  // namespace usvtune
