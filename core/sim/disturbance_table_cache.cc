#include "core/sim/disturbance_table_cache.h"

#include <bit>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace usvtune {
namespace {

using Key = std::vector<std::uint64_t>;

void Put(Key* key, double v) { key->push_back(std::bit_cast<std::uint64_t>(v)); }
void Put(Key* key, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) Put(key, v[i]);
}

// Every bit the table depends on, each term tagged by its alternative.
Key TableKey(const Scenario& s) {
  Key key;
  Put(&key, s.sim.Ts);
  key.push_back(static_cast<std::uint64_t>(s.sim.substeps));
  key.push_back(static_cast<std::uint64_t>(s.sim.steps()));
  for (const DisturbanceTerm& term : s.disturbances) {
    key.push_back(term.index());
    std::visit(
        [&key](const auto& d) {
          using T = std::decay_t<decltype(d)>;
          if constexpr (std::is_same_v<T, BiasDisturbance>) {
            Put(&key, d.value);
          } else if constexpr (std::is_same_v<T, SinusoidDisturbance>) {
            Put(&key, d.amplitude);
            Put(&key, d.omega);
            Put(&key, d.phase);
          } else if constexpr (std::is_same_v<T, PolynomialDisturbance>) {
            Put(&key, d.d0);
            Put(&key, d.d1);
            Put(&key, d.d2);
          } else if constexpr (std::is_same_v<T, WindOptions>) {
            // Wind is state-dependent and not tabulated, but its fields
            // stay in the key so that the key is the whole disturbance.
            for (double v : {d.speed_m_s, d.direction_rad, d.rho_air, d.cx, d.cy, d.cn, d.length_m,
                             d.frontal_area_m2, d.lateral_area_m2})
              Put(&key, v);
          } else {
            static_assert(std::is_same_v<T, WaveOptions>);
            for (double v : {d.hs_m, d.tp_s, d.gamma, d.direction_rad}) Put(&key, v);
            Put(&key, d.gain);
            key.push_back(static_cast<std::uint64_t>(d.components));
            key.push_back(d.seed);
          }
        },
        term);
  }
  return key;
}

// Values by key, most recently used first, bounded by their bytes and
// their number (the least recently used go first, never the newest).
// Used under the cache's lock.
template <typename Value>
class Lru {
 public:
  // The value of `key`, moved to the front; null if absent.
  const Value* Find(const Key& key) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->key != key) continue;
      entries_.splice(entries_.begin(), entries_, it);
      return &entries_.front().value;
    }
    return nullptr;
  }
  // Adds a value that Find did not find.
  void Insert(Key key, Value value, std::size_t bytes) {
    entries_.push_front({std::move(key), std::move(value), bytes});
    bytes_ += bytes;
    // Without tables, entries are small; still keep their number bounded.
    while (entries_.size() > 1 &&
           (bytes_ > kDisturbanceCacheBytes || entries_.size() > kMaxDisturbanceCacheEntries)) {
      bytes_ -= entries_.back().bytes;
      entries_.pop_back();
    }
  }
  void Clear() {
    entries_.clear();
    bytes_ = 0;
  }

 private:
  struct Entry {
    Key key;
    Value value;
    std::size_t bytes;
  };
  std::list<Entry> entries_;
  std::size_t bytes_ = 0;
};

// A wave train's ζ at the stage times of a grid (DisturbanceTable::
// Elevations), shared by the tables of scenarios that differ elsewhere
// (bench_paper's "waves" and "wind_waves").
using Elevations = std::shared_ptr<const std::vector<double>>;

struct Cache {
  std::mutex mutex;
  Lru<SharedDisturbance> tables;
  Lru<Elevations> elevations;
};

Cache& TheCache() {
  static Cache cache;
  return cache;
}

// ζ depends on the train's draw only: H_s, T_p, γ, N and the seed
// (WaveTrain's constructor), not on its direction or gain.
Key ElevationKey(const WaveOptions& o, const Scenario& s) {
  Key key;
  Put(&key, s.sim.Ts);
  key.push_back(static_cast<std::uint64_t>(s.sim.substeps));
  key.push_back(static_cast<std::uint64_t>(s.sim.steps()));
  for (double v : {o.hs_m, o.tp_s, o.gamma}) Put(&key, v);
  key.push_back(static_cast<std::uint64_t>(o.components));
  key.push_back(o.seed);
  return key;
}

// The ζ series of `wave` on the scenario's grid, computed on first use
// (outside the lock, as the tables) and kept while the cache's bytes allow.
Elevations ElevationsFor(const WaveTrain& wave, const Scenario& s) {
  Key key = ElevationKey(wave.options(), s);
  Cache& cache = TheCache();
  {
    const std::lock_guard<std::mutex> lock(cache.mutex);
    if (const Elevations* found = cache.elevations.Find(key)) return *found;
  }
  auto zeta = std::make_shared<const std::vector<double>>(
      DisturbanceTable::Elevations(wave, s.sim.Ts, s.sim.substeps, s.sim.steps()));
  const std::lock_guard<std::mutex> lock(cache.mutex);
  if (const Elevations* found = cache.elevations.Find(key)) return *found;
  cache.elevations.Insert(std::move(key), zeta, zeta->size() * sizeof(double));
  return zeta;
}

}  // namespace

SharedDisturbance SharedDisturbanceFor(const Scenario& scenario) {
  Key key = TableKey(scenario);
  Cache& cache = TheCache();
  {
    const std::lock_guard<std::mutex> lock(cache.mutex);
    if (const SharedDisturbance* found = cache.tables.Find(key)) return *found;
  }
  // Built outside the lock, so that a Monte Carlo campaign's threads (one
  // disturbance seed per run) build theirs in parallel. Two threads that
  // race for the same key build equal values; the first inserted is kept.
  SharedDisturbance built;
  auto sum = std::make_shared<const DisturbanceSum>(scenario.disturbances);
  const long periods = scenario.sim.steps();
  if (sum->time_dependent() &&
      DisturbanceTable::Bytes(*sum, scenario.sim.substeps, periods) <= kMaxDisturbanceTableBytes) {
    std::vector<Elevations> zeta;
    std::vector<const double*> columns;
    for (int w = 0; w < sum->wave_count(); ++w) {
      zeta.push_back(ElevationsFor(sum->wave(w), scenario));
      columns.push_back(zeta.back()->data());
    }
    built.table = std::make_shared<const DisturbanceTable>(*sum, scenario.sim.Ts,
                                                           scenario.sim.substeps, periods, columns);
  }
  built.sum = std::move(sum);
  const std::size_t bytes = built.table ? built.table->bytes() : 0;
  const std::lock_guard<std::mutex> lock(cache.mutex);
  if (const SharedDisturbance* found = cache.tables.Find(key)) return *found;
  cache.tables.Insert(std::move(key), built, bytes);
  return built;
}

void ClearDisturbanceTableCache() {
  Cache& cache = TheCache();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  cache.tables.Clear();
  cache.elevations.Clear();
}

}  // namespace usvtune
