#include "optimizers/tuning/margin_constraint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace usvtune {

bool MarginConstraints::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(min_phase_margin_deg >= 0.0 && min_phase_margin_deg < 180.0))
    why << "min_phase_margin_deg = " << min_phase_margin_deg << " must be in [0, 180)";
  else if (!(min_gain_margin_db >= 0.0 && std::isfinite(min_gain_margin_db)))
    why << "min_gain_margin_db = " << min_gain_margin_db << " must be >= 0 and finite";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

double TwoSidedGainMarginDb(const LoopMargins& m) {
  return std::min(m.gain_margin_db, -m.gain_reduction_margin_db);
}

double MarginDeficit(std::span<const LoopMargins> channels, const MarginConstraints& c) {
  double d = 0.0;
  for (const LoopMargins& m : channels) {
    if (!m.closed_loop_stable) return std::numeric_limits<double>::infinity();
    if (c.min_phase_margin_deg > 0.0) {
      const double pm = std::isnan(m.phase_margin_deg) ? 0.0 : m.phase_margin_deg;
      d = std::max(d, (c.min_phase_margin_deg - pm) / c.min_phase_margin_deg);
    }
    if (c.min_gain_margin_db > 0.0)
      d = std::max(d, (c.min_gain_margin_db - TwoSidedGainMarginDb(m)) / c.min_gain_margin_db);
  }
  return d;
}

double MarginPenalty(double deficit, double penalty) {
  if (std::isinf(deficit)) return penalty;
  return penalty * (0.5 + 0.5 * deficit / (1.0 + deficit));
}

}  // namespace usvtune
