// The measurement noise's standard normal draws of one seed (equations.md
// §4.1, (4.1)), drawn once and shared read-only by every batched run of the
// process (issue 12 point 1: the noise sequence does not depend on the state
// or the gains, so a tune's ~1,300 evaluations of a scenario all draw the
// same numbers).
//
// Draw 3 k + i is the i-th call of Rng(seed).Normal() in period k, the order
// in which Simulator::Measure draws them, so y_k,i = η_i(t_k) + σ_i draws[3 k + i]
// gives the scalar run's bits. Lookups are thread-safe; the draws are immutable.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace usvtune {

// The most doubles one cached entry holds (16 MiB: 700,000 periods, T = 7,000 s
// at Ts = 0.01 s); longer sequences are drawn for their run alone.
inline constexpr std::size_t kMaxCachedNoiseDraws = std::size_t{2} << 20;
// At most this many seeds' draws are kept, the least recently used dropped
// first (a Monte Carlo campaign draws a new seed per run).
inline constexpr std::size_t kMaxNoiseCacheEntries = 64;

// The first `count` draws of Rng(seed).Normal(), built on first use.
std::shared_ptr<const std::vector<double>> SharedNoiseDraws(std::uint64_t seed, long count);

// Drops every cached entry (tests; those in use stay alive).
void ClearNoiseDrawCache();

}  // namespace usvtune
