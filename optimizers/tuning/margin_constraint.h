// Loop-margin constraints of the tuning (equations.md §16.4): a candidate
// whose margins fall short costs a graded penalty, above every feasible
// stable run and below every unstable one,
//
//   d   = max over channels of max( (PM_min − PM) / PM_min,
//                                   (GM_min − GM) / GM_min )   (the terms set)
//   J_c = P (1/2 + (1/2) d / (1 + d))   ∈ [P/2, P)   for d > 0,
//
// with GM the smaller of the upper margin and the magnitude of the lower
// (reduction) margin, so that the loop gain may change by GM_min either way.
// A missing gain crossover (PM undefined) counts as PM = 0, a loop that is
// not stable as d = ∞ (J_c = P). It assumes, as the cost's penalties do,
// that a stable run costs less than P/2.
#pragma once

#include <span>
#include <string>

#include "analysis/loop_analysis.h"

namespace usvtune {

struct MarginConstraints {
  double min_phase_margin_deg = 0.0;  // PM_min [deg]; 0: off
  double min_gain_margin_db = 0.0;    // GM_min [dB]; 0: off

  bool active() const { return min_phase_margin_deg > 0.0 || min_gain_margin_db > 0.0; }
  bool IsValid(std::string* error) const;
};

// The gain margin the constraint uses: min(GM_upper, −GM_lower) [dB].
double TwoSidedGainMarginDb(const LoopMargins& m);

// d above (0 when every set constraint holds; +inf for an unstable loop).
double MarginDeficit(std::span<const LoopMargins> channels, const MarginConstraints& c);

// J_c of a deficit d > 0, for the cost's penalty P.
double MarginPenalty(double deficit, double penalty);

}  // namespace usvtune
