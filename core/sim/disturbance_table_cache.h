// One DisturbanceTable per distinct (disturbance, time grid), shared by
// every Simulator of the process (equations.md §9.1, "Disturbance table").
//
// A tune builds a fresh Scenario per cost evaluation (other gains, same
// disturbance), so the table cannot live in the Scenario: it is looked up
// here by a key made of every bit of what it depends on (each disturbance
// term's fields, Ts, substeps and the number of periods). Two scenarios
// share a table only when all of those bits are equal, so a stale table
// cannot be served. Lookups are thread-safe; the tables are immutable.
#pragma once

#include <cstddef>
#include <memory>

#include "core/model/disturbance.h"
#include "core/model/disturbance_table.h"
#include "core/sim/scenario.h"

namespace usvtune {

// How a Simulator evaluates τ_w's state-independent part: from the shared
// table, or summed at every stage (tests, and the reference path).
enum class DisturbancePath { kTabulated, kDirect };

// The largest table built [bytes]; a scenario whose table would be larger
// is simulated with the direct evaluation (same result, slower). A period
// of one substep with one wave train takes 3 stages × (3 + 1) doubles and
// its sample force 3 more, 120 B, so 64 MiB holds 559,240 periods: T ≈
// 5,592 s at Ts = 0.01 s (the shipped configs' sizes are in
// docs/equations.md §9.1).
inline constexpr std::size_t kMaxDisturbanceTableBytes = std::size_t{64} << 20;
// The most bytes the cache keeps alive between runs; the least recently
// used tables go first (tables in use stay alive through their holders).
inline constexpr std::size_t kDisturbanceCacheBytes = std::size_t{256} << 20;
// And at most this many scenarios' disturbances.
inline constexpr std::size_t kMaxDisturbanceCacheEntries = 1024;

// A scenario's compiled disturbance and its table. The compiled sum is
// shared too: building it draws the wave trains and integrates their
// spectrum (20,000 points each, ~2 ms), which would otherwise cost more
// than a 50 s run.
struct SharedDisturbance {
  std::shared_ptr<const DisturbanceSum> sum;      // never null
  std::shared_ptr<const DisturbanceTable> table;  // null: evaluate directly
};

// The compiled scenario.disturbances and their table on the scenario's time
// grid, built on first use. The table is null when nothing depends on time
// or it would exceed kMaxDisturbanceTableBytes.
SharedDisturbance SharedDisturbanceFor(const Scenario& scenario);

// Drops every cached entry (tests; those in use stay alive).
void ClearDisturbanceTableCache();

}  // namespace usvtune
