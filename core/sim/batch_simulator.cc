#include "core/sim/batch_simulator.h"

#include <bit>
#include <cstdint>
#include <sstream>

#include "core/sim/disturbance_table_cache.h"
#include "core/sim/runtime_params.h"

namespace usvtune {
namespace batch_detail {

namespace {

DiscreteEso<double> Design(const ObserverSpec& spec, double omega0, double Ts, ObserverForm form,
                           DesignMemo* memo) {
  if (!memo) return DesignDiscreteEso<double>(spec, omega0, Ts, form);
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  std::vector<std::uint64_t> key = {static_cast<std::uint64_t>(spec.kind),
                                    static_cast<std::uint64_t>(spec.geso_order),
                                    static_cast<std::uint64_t>(form),
                                    bits(spec.b0),
                                    bits(omega0),
                                    bits(Ts),
                                    spec.omegad.size()};
  for (double w : spec.omegad) key.push_back(bits(w));
  for (const auto& [k, design] : *memo)
    if (k == key) return design;
  memo->emplace_back(std::move(key), DesignDiscreteEso<double>(spec, omega0, Ts, form));
  return memo->back().second;
}

}  // namespace

Lane MakeLane(const Scenario& s, DesignMemo* memo) {
  std::string error;
  if (!s.IsValid(&error)) throw std::invalid_argument(error);
  if (s.controller.type != ControllerOptions::Type::kAdrc)
    throw std::invalid_argument("BatchSimulator: controller.type must be adrc");
  Lane lane;
  lane.s = s;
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
  const AdrcOptions& o = s.controller.adrc;
  std::array<DiscreteEso<double>, 3> designs;
  for (int i = 0; i < 3; ++i)
    designs[i] = Design(o.ChannelSpec(i), o.omega0[i], s.sim.Ts, o.form, memo);
  lane.params = AdrcRuntimeParams(s, designs);
  return lane;
}

std::string Differ(const Lane& a, const Lane& b) {
  std::ostringstream why;
  if (a.s.sim.Ts != b.s.sim.Ts)
    why << "sim.Ts differs (" << a.s.sim.Ts << " vs " << b.s.sim.Ts << ")";
  else if (a.s.sim.steps() != b.s.sim.steps())
    why << "sim.T differs (" << a.s.sim.T << " vs " << b.s.sim.T << ")";
  else if (a.s.sim.substeps != b.s.sim.substeps)
    why << "sim.substeps differs";
  else if (a.params.mapping != b.params.mapping)
    why << "controller.mapping differs";
  for (int c = 0; c < runtime::kChannels && why.str().empty(); ++c) {
    const runtime::ChannelParams<double>& p = a.params.channel[c];
    const runtime::ChannelParams<double>& q = b.params.channel[c];
    const runtime::ObserverParams<double>& o = p.observer;
    const runtime::ObserverParams<double>& r = q.observer;
    if (o.form != r.form || o.n != r.n || o.output_index != r.output_index ||
        o.p_index != r.p_index || o.v_index != r.v_index || o.f_index != r.f_index ||
        o.integral != r.integral)
      why << "channel " << c << ": the observer structure differs (variant, form or size)";
    else if (p.feedforward != q.feedforward)
      why << "controller.feedforward differs";
    else if (p.saturate != q.saturate || p.rate_limit != q.rate_limit)
      why << "channel " << c << ": saturation or rate limit on in one lane only";
  }
  return why.str();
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
  const DisturbanceSum& sum = *lane.sum;
  if (lane.table && k < lane.table->periods()) {
    // DisturbanceSum::Evaluate(t, ψ, ν) with ζ_w(t) read: the same terms in
    // the same order (time-only force, winds, waves).
    const double cos_psi = std::cos(x[2]), sin_psi = std::sin(x[2]);
    const Eigen::Vector3d nu_b = x.tail<3>();
    const double* stage = lane.table->Stage(k * lane.table->substeps(), 0);
    Eigen::Vector3d tau = sum.TimeForce(t, nullptr);
    for (int w = 0; w < sum.wind_count(); ++w)
      tau += WindForce(sum.wind(w), cos_psi, sin_psi, nu_b);
    for (int w = 0; w < sum.wave_count(); ++w)
      tau += sum.wave(w).ForceFromElevation(stage[3 + w], cos_psi, sin_psi);
    *tau_w = tau;
  } else {
    *tau_w = sum.Evaluate(t, x[2], x.tail<3>());
  }
  if (f)
    *f = TrueDisturbanceOf(lane.s.plant, x, tau_b + *tau_w, u_applied, lane.s.controller.adrc.b0);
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
