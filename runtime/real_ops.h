// The few operations on Real that are not plain arithmetic, for the runtime's
// generic code: a per-value choice and whether any value holds a condition.
// For a scalar Real (double, float) they are the obvious ternary and bool;
// a lane type (core/sim/lanes.h) overloads them for its masks, found by
// argument-dependent lookup, so the same runtime code steps K scenarios at
// once (issue 12, point 2). Plain C++17, nothing else.
#pragma once

namespace usvtune {
namespace runtime {

// m ? a : b; a comparison of scalars gives a bool (or, combined with |, an int).
template <typename Real>
inline Real Select(bool m, Real a, Real b) {
  return m ? a : b;
}

inline bool AnyTrue(bool m) { return m; }

}  // namespace runtime
}  // namespace usvtune
