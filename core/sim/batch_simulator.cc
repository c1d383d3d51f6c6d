#include "core/sim/batch_simulator.h"

#include <bit>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/sim/disturbance_table_cache.h"
#include "core/sim/runtime_params.h"

namespace usvtune {
namespace batch_detail {

namespace {

// The discrete observers designed last on this thread, by every bit of what
// a design depends on (ObserverSpec, ω0, Ts, form). The lanes of a batch
// share their gains, and so do the batches of one robust-cost evaluation,
// a Monte Carlo campaign and a bench matrix: each distinct channel is
// designed once, not once per batch (the design, a 2n × 2n matrix
// exponential and two solves, cost a tenth of a 10 s batch of NHESO).
// The same key gives the same bits, so a cached design is the one
// DesignDiscreteEso would return. Per thread: no lock, and no order
// between threads to depend on.
constexpr std::size_t kCachedDesigns = 32;

DiscreteEso<double> Design(const ObserverSpec& spec, double omega0, double Ts, ObserverForm form) {
  using Key = std::vector<std::uint64_t>;
  thread_local std::vector<std::pair<Key, DiscreteEso<double>>> cache;
  thread_local std::size_t next = 0;  // the entry replaced next, once full
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  Key key = {static_cast<std::uint64_t>(spec.kind),
             static_cast<std::uint64_t>(spec.geso_order),
             static_cast<std::uint64_t>(form),
             bits(spec.b0),
             bits(omega0),
             bits(Ts),
             spec.omegad.size()};
  for (double w : spec.omegad) key.push_back(bits(w));
  for (const auto& [k, design] : cache)
    if (k == key) return design;
  DiscreteEso<double> design = DesignDiscreteEso<double>(spec, omega0, Ts, form);
  if (cache.size() < kCachedDesigns) {
    cache.emplace_back(std::move(key), design);
  } else {
    cache[next] = {std::move(key), design};
    next = (next + 1) % kCachedDesigns;
  }
  return design;
}

}  // namespace

Lane MakeLane(const Scenario& s, bool with_disturbance) {
  std::string error;
  if (!s.IsValid(&error)) throw std::invalid_argument(error);
  if (s.controller.type != ControllerOptions::Type::kAdrc)
    throw std::invalid_argument("BatchSimulator: controller.type must be adrc");
  Lane lane;
  lane.s = s;
  const AdrcOptions& o = s.controller.adrc;
  std::array<DiscreteEso<double>, 3> designs;
  for (int i = 0; i < 3; ++i) designs[i] = Design(o.ChannelSpec(i), o.omega0[i], s.sim.Ts, o.form);
  lane.params = AdrcRuntimeParams(s, designs);
  if (!with_disturbance) return lane;
  SharedDisturbance shared = SharedDisturbanceFor(s);
  lane.sum = std::move(shared.sum);
  lane.table = std::move(shared.table);
  // The lanes read τ_w's time-only part from the table; without one only a
  // disturbance that does not depend on time can be evaluated directly
  // (PlantStepper's phasor path is not replayed here).
  if (lane.table && (lane.table->Ts() != s.sim.Ts || lane.table->substeps() != s.sim.substeps ||
                     lane.table->periods() < s.sim.steps()))
    throw std::invalid_argument("BatchSimulator: the disturbance table has another time grid");
  if (!lane.table && lane.sum->time_dependent())
    throw std::invalid_argument(
        "BatchSimulator: a time-dependent disturbance without a table (larger than "
        "kMaxDisturbanceTableBytes)");
  return lane;
}

std::string Differ(const Lane& a, const Lane& b) {
  // A stream only for a message with numbers: this runs for every lane of
  // every batch, and nearly always finds no difference.
  const auto values = [](double x, double y) {
    std::ostringstream o;
    o << " (" << x << " vs " << y << ")";
    return o.str();
  };
  if (a.s.sim.Ts != b.s.sim.Ts) return "sim.Ts differs" + values(a.s.sim.Ts, b.s.sim.Ts);
  if (a.s.sim.steps() != b.s.sim.steps()) return "sim.T differs" + values(a.s.sim.T, b.s.sim.T);
  if (a.s.sim.substeps != b.s.sim.substeps) return "sim.substeps differs";
  if (a.params.mapping != b.params.mapping) return "controller.mapping differs";
  for (int c = 0; c < runtime::kChannels; ++c) {
    const runtime::ChannelParams<double>& p = a.params.channel[c];
    const runtime::ChannelParams<double>& q = b.params.channel[c];
    const runtime::ObserverParams<double>& o = p.observer;
    const runtime::ObserverParams<double>& r = q.observer;
    if (o.form != r.form || o.n != r.n || o.output_index != r.output_index ||
        o.p_index != r.p_index || o.v_index != r.v_index || o.f_index != r.f_index ||
        o.integral != r.integral)
      return "channel " + std::to_string(c) +
             ": the observer structure differs (variant, form or size)";
    if (p.feedforward != q.feedforward) return "controller.feedforward differs";
    if (p.saturate != q.saturate || p.rate_limit != q.rate_limit)
      return "channel " + std::to_string(c) + ": saturation or rate limit on in one lane only";
  }
  return "";
}

bool SameReference(const ReferenceOptions& a, const ReferenceOptions& b) {
  // Bit for bit (−0 and +0 could give other sums), the table by identity.
  const auto same = [](double x, double y) {
    return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
  };
  return a.type == b.type && same(a.x0, b.x0) && same(a.y0, b.y0) && same(a.psi0, b.psi0) &&
         same(a.radius, b.radius) && same(a.speed, b.speed) && a.clockwise == b.clockwise &&
         a.table == b.table;
}

void LaneDisturbance(const Lane& lane, long k, double t, const State6& x,
                     const Eigen::Vector3d& tau_b, const Eigen::Vector3d& u_applied,
                     Eigen::Vector3d* tau_w, Eigen::Vector3d* f) {
  SampleDisturbance(*lane.sum, lane.table.get(), lane.s.plant, k, t, x, tau_b, u_applied,
                    lane.s.controller.adrc.b0, tau_w, f);
}

std::string Incompatible(const Scenario& a, const Scenario& b) {
  try {
    const Lane la = MakeLane(a);
    const Lane lb = MakeLane(b);
    return Differ(la, lb);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

}  // namespace batch_detail
}  // namespace usvtune
