#include "core/sim/noise_draws.h"

#include <list>
#include <mutex>
#include <utility>

#include "core/model/random.h"

namespace usvtune {
namespace {

struct Entry {
  std::uint64_t seed;
  long count;
  std::shared_ptr<const std::vector<double>> draws;
};

struct Cache {
  std::mutex mutex;
  std::list<Entry> entries;  // most recently used first
};

Cache& TheCache() {
  static Cache cache;
  return cache;
}

// A longer cached sequence of the same seed serves a shorter request: its
// first draws are the same numbers.
std::shared_ptr<const std::vector<double>> Find(Cache& cache, std::uint64_t seed, long count) {
  for (auto it = cache.entries.begin(); it != cache.entries.end(); ++it) {
    if (it->seed != seed || it->count < count) continue;
    cache.entries.splice(cache.entries.begin(), cache.entries, it);
    return cache.entries.front().draws;
  }
  return nullptr;
}

}  // namespace

std::shared_ptr<const std::vector<double>> SharedNoiseDraws(std::uint64_t seed, long count) {
  Cache& cache = TheCache();
  {
    const std::lock_guard<std::mutex> lock(cache.mutex);
    if (auto found = Find(cache, seed, count)) return found;
  }
  // Drawn outside the lock, so that a Monte Carlo campaign's threads draw
  // theirs in parallel; two threads racing for one seed draw equal numbers.
  auto draws = std::make_shared<std::vector<double>>(static_cast<std::size_t>(count));
  Rng rng(seed);
  for (double& d : *draws) d = rng.Normal();
  std::shared_ptr<const std::vector<double>> out = std::move(draws);
  if (static_cast<std::size_t>(count) > kMaxCachedNoiseDraws) return out;
  const std::lock_guard<std::mutex> lock(cache.mutex);
  if (auto found = Find(cache, seed, count)) return found;
  cache.entries.push_front({seed, count, out});
  while (cache.entries.size() > kMaxNoiseCacheEntries) cache.entries.pop_back();
  return out;
}

void ClearNoiseDrawCache() {
  Cache& cache = TheCache();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  cache.entries.clear();
}

}  // namespace usvtune
