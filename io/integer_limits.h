// Upper bounds of the integer config keys that several readers share
// (docs/config_reference.md): far above any useful value, low enough that
// the int each is stored in, and the work it buys, stay bounded.
#pragma once

namespace usvtune {

inline constexpr long long kMaxSubsteps = 10000;  // RK4 plant steps per period
inline constexpr long long kMaxThreads = 1024;    // worker threads

}  // namespace usvtune
