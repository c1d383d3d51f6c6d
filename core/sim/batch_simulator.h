// K closed-loop ADRC runs stepped together, one per lane of Lanes<K>
// (core/sim/lanes.h), in structure-of-arrays form (issue 12 point 2,
// equations.md §9.6). Each lane runs Simulator::RunAdrc's step order
// (equations.md §9) on its own scenario with the same operations in the
// same order, so a lane gives the scalar run's numbers (the test asks 1e-12
// relative; with the same compiler flags they are the same bits):
//
//   - the controller is the runtime's (runtime/adrc_controller.h) with
//     Real = Lanes<K>, not a second copy;
//   - the plant is the vessel model's template (core/model/vessel_model.h)
//     and its RK4 step (core/model/vessel_rk4.h) on Lanes, with PlantStepper's carried heading
//     (equations.md §9.1, "Code choice") replayed lane by lane;
//   - τ_w's state-independent part comes from each lane's scenario's shared
//     DisturbanceTable; the heading- and velocity-dependent products are
//     evaluated per lane, as DisturbanceSum::EvaluateTabulated does them.
//
// What the lanes must share (BatchSimulator::Incompatible names the first
// difference): controller type ADRC, Ts, the number of periods, substeps,
// the mapping, and the observer structure of every channel (variant, form,
// number of states, which states are p̂, v̂, f̂, integral or not), the law's
// feedforward, and which channels saturate or rate-limit. Anything else may
// differ: gains (ω0, ωc, b0), nominal and true hull, limit values, the
// disturbance (as long as it is tabulated, or does not depend on time), the
// reference, the noise and its seed, the initial state and the bounds.
//
// A lane that leaves the bounds (equations.md §11) is masked from that
// sample on: its status keeps the failure time and reason, its sink sums
// stop (BatchSample::active), and the other lanes go on. Fewer scenarios
// than K: the spare lanes run a copy of the first and are never active.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/estimation/eso.h"
#include "core/model/disturbance.h"
#include "core/model/disturbance_table.h"
#include "core/model/random.h"
#include "core/model/reference.h"
#include "core/model/vessel_model.h"
#include "core/model/vessel_rk4.h"
#include "core/model/waves.h"
#include "core/model/wind.h"
#include "core/sim/heading_rotation.h"
#include "core/sim/lanes.h"
#include "core/sim/noise_draws.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "runtime/adrc_controller.h"

namespace usvtune {

// One period of all lanes, what StepSample holds for one run.
template <int K>
struct BatchSample {
  using L = Lanes<K>;
  long k = 0;
  double t = 0.0;
  LaneMask<K> active{};   // lanes whose run includes this sample
  Vec6<L> x;              // [η; ν]
  L r[3], rd[3], rdd[3];  // reference at t_k
  L y[3];                 // measured pose
  L tau_b[3];             // applied force τ_k
  L u_applied[3];         // its virtual input
  L p_hat[3], v_hat[3], f_hat[3];
  // τ_w(t_k, x_k) and the true total disturbance f = η̈ − b0 U_applied of
  // each active lane, StepSample::tau_w and ::f of its scalar run (the same
  // operations, BatchSimulator::EmitDisturbance): computed only for sinks
  // that declare kWantsDisturbance (τ_w) or kWantsTrueDisturbance (both),
  // so that the plain step pays nothing; zero otherwise.
  L tau_w[3], f[3];
};

// Lane l of a BatchSample as the StepSample the scalar simulator hands its
// sink (every field; τ_w and f are zero unless the batch's sink asked).
template <int K>
void LaneSample(const BatchSample<K>& b, int l, StepSample* s) {
  s->k = b.k;
  s->t = b.t;
  for (int i = 0; i < 6; ++i) s->x[i] = b.x[i][l];
  for (int i = 0; i < 3; ++i) {
    s->ref.r[i] = b.r[i][l];
    s->ref.rd[i] = b.rd[i][l];
    s->ref.rdd[i] = b.rdd[i][l];
    s->y[i] = b.y[i][l];
    s->tau_b[i] = b.tau_b[i][l];
    s->u_applied[i] = b.u_applied[i][l];
    s->p_hat[i] = b.p_hat[i][l];
    s->v_hat[i] = b.v_hat[i][l];
    s->f_hat[i] = b.f_hat[i][l];
    s->tau_w[i] = b.tau_w[i][l];
    s->f[i] = b.f[i][l];
  }
}

namespace batch_detail {
// One lane's scenario with what its run needs, built once (batch_simulator.cc).
struct Lane {
  Scenario s;
  std::shared_ptr<const DisturbanceSum> sum;
  std::shared_ptr<const DisturbanceTable> table;  // null: τ_w independent of time
  runtime::AdrcParams<double> params;
};
// Validates (std::invalid_argument) and designs (each distinct channel once
// per thread while it is among the last designs: batch_simulator.cc);
// refuses an unbatchable one. Without the disturbance (sum and table left
// null): what Differ compares, for grouping runs into batches without
// tabulating their disturbances first; a disturbance that cannot batch is
// then found by BatchSimulator's constructor.
Lane MakeLane(const Scenario& s, bool with_disturbance = true);
// "" when the two lanes can run in one batch, else the first difference.
std::string Differ(const Lane& a, const Lane& b);
std::string Incompatible(const Scenario& a, const Scenario& b);
// Whether two references give the same r(t) (every field equal, the same table).
bool SameReference(const ReferenceOptions& a, const ReferenceOptions& b);
// τ_w(t_k, x) of one lane at period k (t = k Ts) with Simulator::
// Disturbance's sums, and, when `f` is not null, its true total disturbance
// f = η̈ − b0 U_applied under τ_b + τ_w, Simulator::TrueDisturbance's
// operations (StepSample::f, equations.md §6): the scalar run's bits. The
// wave elevations ζ(t_k) come from the lane's table, whose first stage of
// substep k·substeps is ζ at the same t_k (DisturbanceTable: the same
// Elevation call), so the scalar sum of ζ's components is not repeated;
// the time-only force is summed directly (the table's carries its phasors,
// Evaluate does not). Out of line: only the sinks that ask pay for it.
void LaneDisturbance(const Lane& lane, long k, double t, const State6& x,
                     const Eigen::Vector3d& tau_b, const Eigen::Vector3d& u_applied,
                     Eigen::Vector3d* tau_w, Eigen::Vector3d* f);
}  // namespace batch_detail

template <int K>
class BatchSimulator {
 public:
  using L = Lanes<K>;

  // Why scenario b cannot share a batch with scenario a ("" when it can);
  // also refuses one that is not batchable alone (not ADRC, or a
  // time-dependent disturbance without a table). Throws
  // std::invalid_argument for an invalid scenario.
  static std::string Incompatible(const Scenario& a, const Scenario& b) {
    return batch_detail::Incompatible(a, b);
  }

  // 1 … K scenarios, pairwise compatible (throws std::invalid_argument,
  // naming the lane and the difference, otherwise). They are copied.
  explicit BatchSimulator(std::span<const Scenario* const> scenarios);

  int lanes_used() const { return used_; }
  const Scenario& scenario(int lane) const { return lanes_[lane].s; }

  // Runs the whole horizon of every lane, handing each period to
  // `sink(const BatchSample<K>&)`; the status of each used lane (spare
  // lanes: a default RunStatus with 0 samples).
  template <typename Sink>
  std::array<RunStatus, K> Run(Sink&& sink) const;

 private:
  using Lane = batch_detail::Lane;

  // Flattened: the controller's step (observer, law, actuator map) and the
  // reference of each period are inlined whole into the loop. Out of line,
  // each call spills every live lane register (all vector registers are
  // caller-saved) and passes the lanes through memory. The attribute here,
  // not always_inline on the runtime's and the reference's functions, so
  // that the scalar simulator's code stays as the compiler chooses it.
  template <int N, typename Sink>
  __attribute__((flatten)) std::array<RunStatus, K> RunAdrc(Sink& sink) const;

  // smp->tau_w (and smp->f when `with_f`) of every active lane, lane by lane
  // through batch_detail::LaneDisturbance, for sinks that ask for them.
  void EmitDisturbance(BatchSample<K>* smp, bool with_f) const;

  // PlantStepper's cos, sin of ψ0 + δ from those of ψ0, lane by lane with
  // its branches as selects (its Taylor series, same operations). Inlined:
  // it runs at every RK4 stage, and a call passes its lanes through memory.
  __attribute__((always_inline)) static void RotateHeading(L c0, L s0, L delta, L psi, L* c, L* s);

  // One wave train of every lane: cos β_wave, sin β_wave and K.
  struct WaveLanes {
    L cos_dir, sin_dir, gain[3];
  };

  std::vector<Lane> lanes_;  // K entries; the spare ones copy lane 0
  int used_ = 0;
  int n_ = 0;
  runtime::AdrcParams<L> params_;
  VesselRates<L> rates_;  // every lane's hull, M⁻¹ as reciprocals
  L error_bound_[3], velocity_bound_;
  // τ_w's state-dependent products on the lanes (wind w of every lane in
  // wind_[w], wave train j in wave_[j]) when every lane has as many wind
  // terms and wave trains; otherwise each lane's DisturbanceSum, one by one.
  bool lane_force_ = false;
  std::vector<WindCoefficients<L>> wind_;
  std::vector<WaveLanes> wave_;
  // The first lane with the same reference: each distinct one is evaluated
  // once per period and copied (all lanes share lane 0's in a tune).
  int ref_owner_[K];
  bool one_reference_ = false;
};

// Lanes per batch of this build (kDefaultLanes), for the callers.
using DefaultBatchSimulator = BatchSimulator<kDefaultLanes>;

// ---------------------------------------------------------------------------

template <int K>
__attribute__((always_inline)) inline void BatchSimulator<K>::RotateHeading(L c0, L s0, L delta,
                                                                            L psi, L* c, L* s) {
  L cr, sr;
  RotateBySmallAngle(c0, s0, delta, &cr, &sr);
  const LaneMask<K> zero = delta == L(0.0);
  const LaneMask<K> small = abs(delta) < L(kSmallHeadingStep);
  const LaneMask<K> direct = !(zero | small);
  if (AnyTrue(direct)) {
    for (int l = 0; l < K; ++l) {
      if (!direct[l]) continue;
      cr.set(l, std::cos(psi[l]));
      sr.set(l, std::sin(psi[l]));
    }
  }
  *c = Select(zero, c0, cr);
  *s = Select(zero, s0, sr);
}

template <int K>
BatchSimulator<K>::BatchSimulator(std::span<const Scenario* const> scenarios) {
  used_ = static_cast<int>(scenarios.size());
  if (used_ < 1 || used_ > K)
    throw std::invalid_argument("BatchSimulator: needs 1 … " + std::to_string(K) + " scenarios");
  lanes_.reserve(K);
  for (int l = 0; l < used_; ++l) {
    lanes_.push_back(batch_detail::MakeLane(*scenarios[l]));
    if (l == 0) continue;
    const std::string why = batch_detail::Differ(lanes_[0], lanes_[l]);
    if (!why.empty())
      throw std::invalid_argument("BatchSimulator: lane " + std::to_string(l) + ": " + why);
  }
  while (static_cast<int>(lanes_.size()) < K) lanes_.push_back(lanes_[0]);
  n_ = lanes_[0].params.channel[0].observer.n;
  // Structure from lane 0 (Differ checked it is every lane's), values per lane.
  params_.mapping = lanes_[0].params.mapping;
  params_.Ts = lanes_[0].params.Ts;
  for (int c = 0; c < runtime::kChannels; ++c) {
    const runtime::ChannelParams<double>& c0 = lanes_[0].params.channel[c];
    runtime::ChannelParams<L>& cl = params_.channel[c];
    runtime::ObserverParams<L>& o = cl.observer;
    o.form = c0.observer.form;
    o.n = c0.observer.n;
    o.output_index = c0.observer.output_index;
    o.p_index = c0.observer.p_index;
    o.v_index = c0.observer.v_index;
    o.f_index = c0.observer.f_index;
    o.integral = c0.observer.integral;
    cl.feedforward = c0.feedforward;
    cl.saturate = c0.saturate;
    cl.rate_limit = c0.rate_limit;
    for (int l = 0; l < K; ++l) {
      const runtime::ChannelParams<double>& p = lanes_[l].params.channel[c];
      for (int i = 0; i < runtime::kMaxStates; ++i) {
        o.Bd[i].set(l, p.observer.Bd[i]);
        o.L[i].set(l, p.observer.L[i]);
        for (int j = 0; j < runtime::kMaxStates; ++j) o.Ad[i][j].set(l, p.observer.Ad[i][j]);
      }
      cl.kp.set(l, p.kp);
      cl.kd.set(l, p.kd);
      cl.b0.set(l, p.b0);
      cl.mass.set(l, p.mass);
      cl.tau_max.set(l, p.tau_max);
      cl.tau_rate_max.set(l, p.tau_rate_max);
    }
  }
  HullParamsT<L> hull;
  for (int l = 0; l < K; ++l) {
    const Scenario& s = lanes_[l].s;
    for (int j = 0; j < HullParams::kSize; ++j) hull[j].set(l, s.plant[j]);
    for (int i = 0; i < 3; ++i) error_bound_[i].set(l, s.sim.error_bound[i]);
    velocity_bound_.set(l, s.sim.velocity_bound);
  }
  rates_ = VesselRates<L>(hull);

  const DisturbanceSum& d0 = *lanes_[0].sum;
  lane_force_ = true;
  for (int l = 1; l < K; ++l)
    lane_force_ &= lanes_[l].sum->wind_count() == d0.wind_count() &&
                   lanes_[l].sum->wave_count() == d0.wave_count();
  if (lane_force_) {
    wind_.resize(d0.wind_count());
    for (int w = 0; w < d0.wind_count(); ++w)
      for (int l = 0; l < K; ++l) {
        const WindCoefficients<double> c = MakeWindCoefficients(lanes_[l].sum->wind(w));
        WindCoefficients<L>& o = wind_[w];
        o.speed.set(l, c.speed);
        o.rho_air.set(l, c.rho_air);
        o.cx.set(l, c.cx);
        o.cy.set(l, c.cy);
        o.cn.set(l, c.cn);
        o.length.set(l, c.length);
        o.frontal_area.set(l, c.frontal_area);
        o.lateral_area.set(l, c.lateral_area);
        o.cos_dir.set(l, c.cos_dir);
        o.sin_dir.set(l, c.sin_dir);
      }
    wave_.resize(d0.wave_count());
    for (int j = 0; j < d0.wave_count(); ++j)
      for (int l = 0; l < K; ++l) {
        const WaveTrain& w = lanes_[l].sum->wave(j);
        wave_[j].cos_dir.set(l, w.cos_dir());
        wave_[j].sin_dir.set(l, w.sin_dir());
        for (int d = 0; d < 3; ++d) wave_[j].gain[d].set(l, w.options().gain[d]);
      }
  }
  one_reference_ = true;
  for (int l = 0; l < K; ++l) {
    ref_owner_[l] = l;
    for (int m = 0; m < l; ++m)
      if (batch_detail::SameReference(lanes_[m].s.reference, lanes_[l].s.reference)) {
        ref_owner_[l] = m;
        break;
      }
    one_reference_ &= ref_owner_[l] == 0;
  }
}

template <int K>
void BatchSimulator<K>::EmitDisturbance(BatchSample<K>* smp, bool with_f) const {
  for (int l = 0; l < used_; ++l) {
    if (!smp->active[l]) continue;
    State6 x;
    for (int i = 0; i < 6; ++i) x[i] = smp->x[i][l];
    Eigen::Vector3d tau_b, u_applied, tau_w, f;
    for (int i = 0; i < 3; ++i) {
      tau_b[i] = smp->tau_b[i][l];
      u_applied[i] = smp->u_applied[i][l];
    }
    batch_detail::LaneDisturbance(lanes_[l], smp->k, smp->t, x, tau_b, u_applied, &tau_w,
                                  with_f ? &f : nullptr);
    for (int i = 0; i < 3; ++i) {
      smp->tau_w[i].set(l, tau_w[i]);
      if (with_f) smp->f[i].set(l, f[i]);
    }
  }
}

template <int K>
template <typename Sink>
std::array<RunStatus, K> BatchSimulator<K>::Run(Sink&& sink) const {
  std::array<RunStatus, K> status;
  [&]<int... Ns>(std::integer_sequence<int, Ns...>) {
    ((n_ == Ns + 3 ? (status = RunAdrc<Ns + 3>(sink), true) : false) || ...);
  }
  (std::make_integer_sequence<int, kMaxObserverStates - 2>{});
  return status;
}

template <int K>
template <int N, typename Sink>
std::array<RunStatus, K> BatchSimulator<K>::RunAdrc(Sink& sink) const {
  const SimOptions& so = lanes_[0].s.sim;
  const double Ts = so.Ts;
  const long steps = so.steps();
  const int substeps = so.substeps;
  const double h = Ts / substeps;
  const bool rotated = lanes_[0].s.controller.mapping == InputMapping::kRotated;
  constexpr int kRefresh = DisturbanceTable::kRefreshSteps;

  // Per lane, set up once per run (not in the step). The references: one
  // sequence per distinct one.
  std::vector<ReferenceSequence> reference;
  reference.reserve(K);
  int ref_index[K] = {};
  for (int l = 0; l < K; ++l) {
    if (ref_owner_[l] != l) {
      ref_index[l] = ref_index[ref_owner_[l]];
      continue;
    }
    ref_index[l] = static_cast<int>(reference.size());
    reference.emplace_back(lanes_[l].s.reference, Ts);
  }
  // The noise: each lane's draws, shared by every run of its seed
  // (core/sim/noise_draws.h); draw 3 k + i is the scalar run's i-th Normal()
  // of period k. A noise-free lane reads zeros and keeps y = η.
  static constexpr double kNoDraws[3] = {0.0, 0.0, 0.0};
  std::shared_ptr<const std::vector<double>> draws[K];
  const double* noise_base[K];
  long noise_step[K];
  LaneMask<K> noisy = LaneMask<K>::Of(false);
  L sigma[3];
  for (int l = 0; l < K; ++l) {
    const NoiseOptions& n = lanes_[l].s.noise;
    noise_base[l] = kNoDraws;
    noise_step[l] = 0;
    if (!n.enabled()) continue;
    draws[l] = SharedNoiseDraws(n.seed, 3 * (steps + 1));
    noise_base[l] = draws[l]->data();
    noise_step[l] = 3;
    noisy.m[l] = -1;
    for (int i = 0; i < 3; ++i) sigma[i].set(l, n.std[i]);
  }
  const bool any_noisy = AnyTrue(noisy);
  // τ_w's time-only part of stage s of substep j at force_base[l] + (3 j +
  // s) force_step[l]: the lane's table (DisturbanceTable::Stage), or, for a
  // disturbance that does not depend on time, its constant (step 0).
  double constant_force[K][4] = {};  // padded: LoadTransposed<4> may read 4
  const double* force_base[K];
  long force_step[K];
  for (int l = 0; l < K; ++l) {
    const Lane& lane = lanes_[l];
    if (lane.table) {
      force_base[l] = lane.table->Stage(0, 0);
      force_step[l] = DisturbanceTable::Stride(*lane.sum);
    } else {
      // d0 + t (d1 + t d2) with d1 = d2 = 0 is d0 at every t ≥ 0, bit for bit.
      const Eigen::Vector3d f = lane.sum->TimeForce(0.0, nullptr);
      for (int d = 0; d < 3; ++d) constant_force[l][d] = f[d];
      force_base[l] = constant_force[l];
      force_step[l] = 0;
    }
  }
  // One table for every lane (a tune's gain sets of one scenario, or lanes
  // that differ in the hull only): its entries are broadcast, not gathered.
  bool one_table = true;
  for (int l = 1; l < K; ++l)
    one_table &= force_base[l] == force_base[0] && force_step[l] == force_step[0];
  // Substep j's stage-0 record of each lane, advanced by 3 records per
  // substep (the table's order) instead of recomputed from j.
  const double* substep_force[K];
  for (int l = 0; l < K; ++l) substep_force[l] = force_base[l];

  runtime::AdrcController<L, N> controller(params_);
  BatchSample<K> smp;
  for (int i = 0; i < 6; ++i)
    for (int l = 0; l < K; ++l) smp.x[i].set(l, lanes_[l].s.sim.initial_state[i]);
  for (int l = 0; l < K; ++l) smp.active.m[l] = l < used_ ? -1 : 0;
  std::array<RunStatus, K> status;

  // PlantStepper's carried values (equations.md §9.1): time and age are
  // common to the lanes, the heading is each lane's.
  int age = kRefresh;
  double t_end = 0.0;
  L psi_end(0.0), cos_end(1.0), sin_end(0.0);
  auto carried_at = [&](double t) { return DisturbanceTable::CarriesTo(age, t_end, t); };

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * Ts;
    smp.k = k;
    smp.t = t;
    // 1. Measure: y = η + σ n, Simulator::Measure's operations.
    for (int i = 0; i < 3; ++i) smp.y[i] = smp.x[i];
    if (any_noisy) {
      for (int i = 0; i < 3; ++i) {
        L n;
        for (int l = 0; l < K; ++l) n.set(l, noise_base[l][k * noise_step[l] + i]);
        smp.y[i] = Select(noisy, smp.x[i] + sigma[i] * n, smp.x[i]);
      }
    }
    if (one_reference_) {
      const ReferenceSample rs = reference[0].At(k);
      for (int i = 0; i < 3; ++i) {
        smp.r[i] = L(rs.r[i]);
        smp.rd[i] = L(rs.rd[i]);
        smp.rdd[i] = L(rs.rdd[i]);
      }
    } else {
      ReferenceSample rs[K];
      for (std::size_t q = 0; q < reference.size(); ++q) rs[q] = reference[q].At(k);
      for (int l = 0; l < K; ++l) {
        const ReferenceSample& r = rs[ref_index[l]];
        for (int i = 0; i < 3; ++i) {
          smp.r[i].set(l, r.r[i]);
          smp.rd[i].set(l, r.rd[i]);
          smp.rdd[i].set(l, r.rdd[i]);
        }
      }
    }
    // 2.–3. The heading's cos/sin carried from the plant where ψ_meas = ψ.
    L cos_psi(1.0), sin_psi(0.0);
    if (rotated) {
      const LaneMask<K> carried = LaneMask<K>::Of(carried_at(t)) & (smp.y[2] == psi_end);
      cos_psi = cos_end;
      sin_psi = sin_end;
      if (!AllTrue(carried)) {
        for (int l = 0; l < K; ++l) {
          if (carried[l]) continue;
          cos_psi.set(l, std::cos(smp.y[2][l]));
          sin_psi.set(l, std::sin(smp.y[2][l]));
        }
      }
    }
    controller.StepWithHeading(smp.y, smp.r, smp.rd, smp.rdd, cos_psi, sin_psi, smp.tau_b);
    for (int i = 0; i < 3; ++i) {
      smp.p_hat[i] = controller.position(i);
      smp.v_hat[i] = controller.velocity(i);
      smp.f_hat[i] = controller.disturbance(i);
      smp.u_applied[i] = controller.applied_virtual_input(i);
    }
    using SinkType = std::remove_cvref_t<Sink>;
    if constexpr (WantsDisturbance<SinkType> || WantsTrueDisturbance<SinkType>)
      EmitDisturbance(&smp, WantsTrueDisturbance<SinkType>);
    sink(std::as_const(smp));
    // Simulator::Check, lane-wise: NaN fails every comparison.
    LaneMask<K> ok = LaneMask<K>::Of(true);
    for (int i = 0; i < 3; ++i) ok = ok & (abs(smp.r[i] - smp.x[i]) <= error_bound_[i]);
    for (int i = 3; i < 6; ++i) ok = ok & (abs(smp.x[i]) <= velocity_bound_);
    ok = ok & IsFinite(smp.tau_b[0] + smp.tau_b[1] + smp.tau_b[2]);
    const LaneMask<K> failed = smp.active & !ok;
    if (AnyTrue(failed)) {
      for (int l = 0; l < K; ++l) {
        if (!failed[l]) continue;
        // Simulator::Check's slow path: name the reason.
        bool finite = true;
        for (int i = 0; i < 6; ++i) finite &= std::isfinite(smp.x[i][l]);
        for (int i = 0; i < 3; ++i)
          finite &= std::isfinite(smp.tau_b[i][l]) && std::isfinite(smp.f_hat[i][l]);
        RunFailure f = finite ? RunFailure::kVelocityBound : RunFailure::kNonFinite;
        for (int i = 0; i < 3 && finite; ++i)
          if (std::abs(smp.r[i][l] - smp.x[i][l]) > error_bound_[i][l]) {
            f = RunFailure::kErrorBound;
            break;
          }
        status[l].stable = false;
        status[l].failure = f;
        status[l].t_fail = t;
        status[l].samples = k + 1;
        smp.active.m[l] = 0;
      }
    }
    if (k == steps || !AnyTrue(smp.active)) {
      for (int l = 0; l < K; ++l)
        if (smp.active[l]) status[l].samples = k + 1;
      break;
    }

    // 4. The plant over [t_k, t_k+1), PlantStepper::Step's tabulated path.
    const long first_substep = k * substeps;
    Vec6<L> out = smp.x;
    const Vec3<L> tau_b(smp.tau_b[0], smp.tau_b[1], smp.tau_b[2]);
    for (int i = 0; i < substeps; ++i) {
      const double t0 = t + i * h;
      const L psi0 = out[2];
      const bool reuse = carried_at(t0);
      if (!reuse) age = 0;
      const LaneMask<K> carried = LaneMask<K>::Of(reuse) & (psi0 == psi_end);
      L c0 = cos_end, s0 = sin_end;
      if (!AllTrue(carried)) {
        for (int l = 0; l < K; ++l) {
          if (carried[l]) continue;
          c0.set(l, std::cos(psi0[l]));
          s0.set(l, std::sin(psi0[l]));
        }
      }
      const long j = first_substep + i;
      if (lane_force_) {
        // τ_w on the lanes: DisturbanceSum::EvaluateTabulated's sums in its
        // order (time-only part, winds, waves), then τ + τ_w.
        const double* stage[3][K];
        for (int st = 0; st < 3; ++st)
          for (int l = 0; l < K; ++l) stage[st][l] = substep_force[l] + st * force_step[l];
        auto force = [&](int st, const L* xs, L* cs, L* sn, L* tau) __attribute__((always_inline)) {
          // Stage 0 is x itself, so δ = ψ − ψ0 = 0 and RotateHeading would
          // give c0, s0 (PlantStepper's δ = 0 branch): skip its series.
          if (st == 0) {
            *cs = c0;
            *sn = s0;
          } else {
            RotateHeading(c0, s0, xs[2] - psi0, xs[2], cs, sn);
          }
          const double* const(&p)[K] = stage[st];
          // The time-only force, then (one wave train or more) ζ of train 0.
          L tw[3], zeta0;
          if (one_table) {
            for (int d = 0; d < 3; ++d) tw[d] = L(p[0][d]);
            if (!wave_.empty()) zeta0 = L(p[0][3]);
          } else if (!wave_.empty()) {
            L rec[4];
            LoadTransposed<4>(p, rec);
            for (int d = 0; d < 3; ++d) tw[d] = rec[d];
            zeta0 = rec[3];
          } else {
            LoadTransposed<3>(p, tw);
          }
          for (const WindCoefficients<L>& w : wind_) {
            L v2, f[3];
            WindForceOf(w, *cs, *sn, xs[3], xs[4], &v2, f);
            const LaneMask<K> calm = v2 == L(0.0);
            for (int d = 0; d < 3; ++d) tw[d] += Select(calm, L(0.0), f[d]);
          }
          for (std::size_t w = 0; w < wave_.size(); ++w) {
            L zeta = zeta0, f[3];
            if (w > 0)
              for (int l = 0; l < K; ++l) zeta.set(l, one_table ? p[0][3 + w] : p[l][3 + w]);
            WaveTrain::ForceOfElevation(zeta, *cs, *sn, wave_[w].cos_dir, wave_[w].sin_dir,
                                        wave_[w].gain, f);
            for (int d = 0; d < 3; ++d) tw[d] += f[d];
          }
          for (int d = 0; d < 3; ++d) tau[d] = tau_b[d] + tw[d];
        };
        VesselRk4Step(rates_, L(h), out.data(), force);
      } else {
        const double stage_t[3] = {t0, t0 + 0.5 * h, t0 + h};
        auto force = [&](int st, const L* xs, L* cs, L* sn, L* tau) {
          if (st == 0) {  // δ = 0, as above
            *cs = c0;
            *sn = s0;
          } else {
            RotateHeading(c0, s0, xs[2] - psi0, xs[2], cs, sn);
          }
          for (int l = 0; l < K; ++l) {
            const Lane& lane = lanes_[l];
            const Eigen::Vector3d nu_l(xs[3][l], xs[4][l], xs[5][l]);
            const Eigen::Vector3d tw_l =
                lane.table ? lane.sum->EvaluateTabulated(lane.table->Stage(j, st), (*cs)[l],
                                                         (*sn)[l], nu_l)
                           : lane.sum->Evaluate(stage_t[st], (*cs)[l], (*sn)[l], nu_l, nullptr);
            for (int d = 0; d < 3; ++d) tau[d].set(l, tau_b[d][l] + tw_l[d]);
          }
        };
        VesselRk4Step(rates_, L(h), out.data(), force);
      }
      for (int l = 0; l < K; ++l) substep_force[l] += 3 * force_step[l];
      ++age;
      t_end = t0 + h;
      psi_end = out[2];
      RotateHeading(c0, s0, out[2] - psi0, out[2], &cos_end, &sin_end);
    }
    smp.x = out;
  }
  return status;
}

}  // namespace usvtune
