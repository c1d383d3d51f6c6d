#include "optimizers/tuning/gain_space.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace usvtune {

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
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

GainSpace::GainSpace(ObserverKind variant, const GainSpaceOptions& options)
    : variant_(variant), options_(options), per_set_(IsHarmonicVariant(variant) ? 3 : 2) {}

std::vector<double> GainSpace::lower() const {
  std::vector<double> v;
  for (int c = 0; c < (options_.per_channel ? 3 : 1); ++c) {
    v.push_back(std::log10(options_.omega0.lo));
    v.push_back(std::log10(options_.omegac.lo));
    if (has_omegad()) v.push_back(std::log10(options_.omegad.lo));
  }
  return v;
}

std::vector<double> GainSpace::upper() const {
  std::vector<double> v;
  for (int c = 0; c < (options_.per_channel ? 3 : 1); ++c) {
    v.push_back(std::log10(options_.omega0.hi));
    v.push_back(std::log10(options_.omegac.hi));
    if (has_omegad()) v.push_back(std::log10(options_.omegad.hi));
  }
  return v;
}

Gains GainSpace::Decode(const std::vector<double>& x) const {
  Gains g;
  for (int c = 0; c < 3; ++c) {
    const int base = options_.per_channel ? c * per_set_ : 0;
    g.omega0[c] = std::pow(10.0, x[base]);
    g.omegac[c] = std::pow(10.0, x[base + 1]);
    g.omegad[c] = has_omegad() ? std::pow(10.0, x[base + 2]) : 1.0;
  }
  return g;
}

std::vector<double> GainSpace::Encode(const AdrcOptions& adrc) const {
  const std::vector<double> lo = lower(), hi = upper();
  std::vector<double> x;
  for (int c = 0; c < (options_.per_channel ? 3 : 1); ++c) {
    x.push_back(std::log10(adrc.omega0[c]));
    x.push_back(std::log10(adrc.omegac[c]));
    if (has_omegad())
      x.push_back(std::log10(adrc.omegad[c].empty() ? 1.0 : adrc.omegad[c].front()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  return x;
}

void GainSpace::Apply(const Gains& g, Scenario* scenario) const {
  AdrcOptions& o = scenario->controller.adrc;
  o.observer = variant_;
  o.omega0 = g.omega0;
  o.omegac = g.omegac;
  if (has_omegad())
    for (int c = 0; c < 3; ++c) o.omegad[c] = {g.omegad[c]};
}

}  // namespace usvtune
