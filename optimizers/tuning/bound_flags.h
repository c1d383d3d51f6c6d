// Which tuned gains ended on their search bound (equations.md §12.2). A
// gain within a small share of the box's log10 range of a bound is
// flagged: the optimum may lie outside the box, which should be widened.
// The share is 1e-3 of log10(hi/lo), e.g. 0.2 % of a factor-100 box in ω:
// far below what the polish (local_xtol_rel ~ 1e-4 in log10 units) moves
// at the end, far above roundoff.
#pragma once

#include <string>
#include <vector>

#include "optimizers/tuning/gain_space.h"

namespace usvtune {

inline constexpr double kBoundRelativeTolerance = 1e-3;  // of the log10 range

struct BoundHit {
  std::string gain;    // "omega0", "omegac", "omegad", "omegaf"; "omega0.y" when per channel
  bool upper = false;  // the upper bound (else the lower)
  double value = 0.0;  // the gain [rad/s]
  GainBounds bounds;   // its search bounds [rad/s]

  // "omega0 (upper)", the results file's "on_bound" entry.
  std::string Label() const;
  // "omegad = 0.1 is on its lower search bound [0.1, 10]; widen tune.bounds.omegad"
  std::string Warning() const;
};

// The entries of the decision vector `x` of `space` (log10 gains) within
// `rel_tol` of the log10 range of a bound, in the order of x.
std::vector<BoundHit> FindBoundHits(const GainSpace& space, const std::vector<double>& x,
                                    double rel_tol = kBoundRelativeTolerance);

}  // namespace usvtune
