#include "optimizers/tuning/bound_flags.h"

#include <cmath>
#include <sstream>

namespace usvtune {
namespace {

// The gain name and bounds of entry i of the decision vector
// (GainSpace's order: the set's entries, sets per channel x, y, ψ).
std::pair<std::string, GainBounds> Entry(const GainSpace& space, std::size_t i) {
  const std::size_t per_set = static_cast<std::size_t>(space.set_size());
  const GainEntry& e = space.entries()[i % per_set];
  std::string name = e.name;
  if (space.options().per_channel) {
    static const char* const kChannels[] = {"x", "y", "psi"};
    name += std::string(".") + kChannels[i / per_set];
  }
  return {name, e.bounds};
}

}  // namespace

std::string BoundHit::Label() const { return gain + (upper ? " (upper)" : " (lower)"); }

std::string BoundHit::Warning() const {
  std::ostringstream s;
  const std::string key = gain.substr(0, gain.find('.'));
  s << gain << " = " << value << " is on its " << (upper ? "upper" : "lower") << " search bound ["
    << bounds.lo << ", " << bounds.hi << "]; widen tune.bounds." << key;
  return s.str();
}

std::vector<BoundHit> FindBoundHits(const GainSpace& space, const std::vector<double>& x,
                                    double rel_tol) {
  const std::vector<double> lo = space.lower(), hi = space.upper();
  std::vector<BoundHit> out;
  for (std::size_t i = 0; i < x.size() && i < lo.size(); ++i) {
    const double tol = rel_tol * (hi[i] - lo[i]);
    const bool at_lo = x[i] - lo[i] <= tol, at_hi = hi[i] - x[i] <= tol;
    if (!at_lo && !at_hi) continue;
    auto [name, bounds] = Entry(space, i);
    out.push_back({std::move(name), at_hi, std::pow(10.0, x[i]), bounds});
  }
  return out;
}

}  // namespace usvtune
