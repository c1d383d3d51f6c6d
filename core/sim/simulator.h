// The closed-loop (or open-loop) simulation of one Scenario, in the step
// order of equations.md §9. Per controller period k (t_k = k Ts):
//
//   1. y_k = η(t_k) + N_k   (N-variants: y_I,k = y_I,k−1 + Ts (y_k + y_k−1)/2)
//   2. current form: ẑ_k = z̄_k + L_c (y_k − C z̄_k); at k = 0, ẑ_0 = [y_0, 0, …]
//   3. U_k from ẑ_k and r(t_k); saturate and map to τ_k
//   4. hold τ_k over [t_k, t_k+1), `substeps` RK4 steps, τ_w at every stage
//   5. z̄_k+1 = A_d ẑ_k + B_d U_k (or the predictive recursion)
//
// Each period is handed to a sink as a StepSample; the sink is a template
// parameter, so a cost evaluation can accumulate its sums without storing
// a trajectory, and the whole step is inlined: no allocation, no virtual call.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include "core/control/control_law.h"
#include "core/control/input_mapping.h"
#include "core/control/open_loop_input.h"
#include "core/control/pid_law.h"
#include "core/estimation/eso.h"
#include "core/model/disturbance.h"
#include "core/model/random.h"
#include "core/model/reference.h"
#include "core/model/vessel_model.h"
#include "core/sim/disturbance_table_cache.h"
#include "core/sim/plant_stepper.h"
#include "core/sim/runtime_params.h"
#include "core/sim/scenario.h"
#include "runtime/adrc_controller.h"

namespace usvtune {

using State6 = Eigen::Matrix<double, 6, 1>;

// What one logged row holds (equations.md §9): η(t_k), ν(t_k), the reference at
// t_k, τ_k, and the estimates ẑ_k that U_k used. The PID (equations.md §15)
// estimates nothing: it logs p̂ = y (the position its law uses), v̂ = the
// velocity of its derivative filter, a y difference through (15.1)'s pole
// (ChannelPid::velocity), and f̂ = 0.
struct StepSample {
  long k = 0;
  double t = 0.0;
  State6 x = State6::Zero();  // [η; ν]
  ReferenceSample ref;
  Eigen::Vector3d y = Eigen::Vector3d::Zero();          // measured pose
  Eigen::Vector3d tau_b = Eigen::Vector3d::Zero();      // applied force
  Eigen::Vector3d u_applied = Eigen::Vector3d::Zero();  // its virtual input
  Eigen::Vector3d p_hat = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_hat = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_hat = Eigen::Vector3d::Zero();  // earth-frame channel units
  // τ_w(t_k, x_k): computed only for sinks that declare kWantsDisturbance
  // (or kWantsTrueDisturbance).
  Eigen::Vector3d tau_w = Eigen::Vector3d::Zero();
  // The true total disturbance of each channel, f = η̈ − b0 U (equations.md §6:
  // ÿ_i = f_i + b0 U_i), what f̂ estimates, in its earth-frame channel units
  // [m/s², m/s², rad/s²]: η̈ from the plant's own derivatives at (t_k, x_k)
  // under τ_k + τ_w(t_k, x_k) (the right limit at t_k: τ_k is held from t_k
  // on), U the applied virtual input U_applied (zero in open loop).
  // Computed only for sinks that declare kWantsTrueDisturbance, so that the
  // plain step pays nothing for it.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
};

enum class RunFailure { kNone, kNonFinite, kErrorBound, kVelocityBound };
const char* RunFailureName(RunFailure f);

struct RunStatus {
  bool stable = true;
  RunFailure failure = RunFailure::kNone;
  double t_fail = 0.0;  // time of the first failing sample [s]
  long samples = 0;     // samples handed to the sink
};

template <typename Sink>
concept WantsDisturbance = requires {
  requires Sink::kWantsDisturbance;
};
template <typename Sink>
concept WantsTrueDisturbance = requires {
  requires Sink::kWantsTrueDisturbance;
};

// τ_w(t_k, x) for the sample of period k (t = k Ts) and, when `f` is not
// null, the true total disturbance f = η̈ − b0 U_applied under τ + τ_w
// (StepSample::f, equations.md §6): DisturbanceSum::Evaluate(t, ψ, ν)'s
// terms in its order (time-only force, winds, waves), with what depends on
// t_k alone read from the table where there is one: the time-only force
// at t_k (SampleForce, summed as Evaluate sums it) and each wave train's
// ζ(t_k) (stage 0 of substep k·substeps, whose time k Ts + 0·h is t_k);
// cos ψ, sin ψ once for both. The same bits as Evaluate, without the
// sinusoids' sincos and the waves' cosines at every logged sample of every
// run. The scalar simulator's and each batch lane's.
inline void SampleDisturbance(const DisturbanceSum& sum, const DisturbanceTable* table,
                              const HullParams& plant, long k, double t, const State6& x,
                              const Eigen::Vector3d& tau_b, const Eigen::Vector3d& u_applied,
                              double b0, Eigen::Vector3d* tau_w, Eigen::Vector3d* f) {
  const double cos_psi = std::cos(x[2]), sin_psi = std::sin(x[2]);
  const Eigen::Vector3d nu_b = x.tail<3>();
  if (table && k < table->periods()) {
    const double* time_force = table->SampleForce(k);
    const double* stage = table->Stage(k * table->substeps(), 0);
    Eigen::Vector3d tau(time_force[0], time_force[1], time_force[2]);
    for (int w = 0; w < sum.wind_count(); ++w)
      tau += WindForce(sum.wind(w), cos_psi, sin_psi, nu_b);
    for (int w = 0; w < sum.wave_count(); ++w)
      tau += sum.wave(w).ForceFromElevation(stage[3 + w], cos_psi, sin_psi);
    *tau_w = tau;
  } else {
    *tau_w = sum.Evaluate(t, cos_psi, sin_psi, nu_b, nullptr);
  }
  if (f)
    *f = EarthAcceleration<double>(plant, cos_psi, sin_psi, nu_b, tau_b + *tau_w) - b0 * u_applied;
}

class Simulator {
 public:
  // Validates (throws std::invalid_argument naming the field) and designs
  // the discrete observers once. The disturbance's state-independent part
  // comes from the process's shared table (core/sim/disturbance_table_cache.h)
  // unless `path` is kDirect; both give the same result. The compiled
  // disturbance is shared the same way (kDirect: compiled for this one).
  explicit Simulator(const Scenario& scenario, DisturbancePath path = DisturbancePath::kTabulated);

  const Scenario& scenario() const { return s_; }
  const DiscreteEso<double>& design(int channel) const { return designs_[channel]; }

  // Runs the whole horizon, handing each sample to `sink(const StepSample&)`.
  template <typename Sink>
  RunStatus Run(Sink&& sink) const;

 private:
  // τ_w and, for a sink that wants it, f of the sample of period k (t =
  // k Ts), as they are logged (usvtune::SampleDisturbance); nothing for a
  // sink that wants neither.
  template <typename Sink>
  void SampleDisturbance(long k, double t, const Eigen::Vector3d& u_applied, double b0,
                         StepSample* smp) const {
    using SinkType = std::remove_cvref_t<Sink>;
    if constexpr (WantsDisturbance<SinkType> || WantsTrueDisturbance<SinkType>)
      usvtune::SampleDisturbance(*disturbance_, table_.get(), s_.plant, k, t, smp->x, smp->tau_b,
                                 u_applied, b0, &smp->tau_w,
                                 WantsTrueDisturbance<SinkType> ? &smp->f : nullptr);
  }

  // Step 1 (equations.md §4.1, (4.1)): y_k = η(t_k) + n_k, the noise drawn
  // from `rng` when the scenario has any.
  Eigen::Vector3d Measure(const State6& x, bool noisy, Rng& rng) const {
    Eigen::Vector3d y = x.head<3>();
    if (noisy)
      for (int i = 0; i < 3; ++i) y[i] += s_.noise.std[i] * rng.Normal();
    return y;
  }
  template <int N, typename Sink>
  RunStatus RunAdrc(Sink& sink) const;
  template <typename Sink>
  RunStatus RunPid(Sink& sink) const;
  template <typename Sink>
  RunStatus RunOpenLoop(Sink& sink) const;
  // Bounds and finiteness (equations.md §11); kNone when the sample is fine.
  RunFailure Check(const StepSample& s) const;

  Scenario s_;
  std::shared_ptr<const DisturbanceSum> disturbance_;  // never null
  std::shared_ptr<const DisturbanceTable> table_;      // null: direct evaluation
  std::array<DiscreteEso<double>, 3> designs_;
  runtime::AdrcParams<double> params_;  // SPEC §14's parameters of the designs
  std::array<ChannelPid, 3> pids_;      // at their k = 0 state; each run copies them
  int n_ = 0;
};

// ---------------------------------------------------------------------------

inline RunFailure Simulator::Check(const StepSample& s) const {
  // Fast path: six comparisons, written so that NaN fails them. A NaN or Inf
  // in τ or f̂ reaches the state within one step and is caught there.
  bool ok = true;
  for (int i = 0; i < 3; ++i) ok &= std::abs(s.ref.r[i] - s.x[i]) <= s_.sim.error_bound[i];
  for (int i = 3; i < 6; ++i) ok &= std::abs(s.x[i]) <= s_.sim.velocity_bound;
  if (ok && std::isfinite(s.tau_b[0] + s.tau_b[1] + s.tau_b[2])) return RunFailure::kNone;
  // Slow path, once per failed run: name the reason.
  if (!s.x.allFinite() || !s.tau_b.allFinite() || !s.f_hat.allFinite())
    return RunFailure::kNonFinite;
  for (int i = 0; i < 3; ++i)
    if (std::abs(s.ref.r[i] - s.x[i]) > s_.sim.error_bound[i]) return RunFailure::kErrorBound;
  return RunFailure::kVelocityBound;
}

template <typename Sink>
RunStatus Simulator::Run(Sink&& sink) const {
  if (s_.controller.type == ControllerOptions::Type::kOpenLoop) return RunOpenLoop(sink);
  if (s_.controller.type == ControllerOptions::Type::kPid) return RunPid(sink);
  // One instantiation per observer size, chosen once per run.
  return [&]<int... Ns>(std::integer_sequence<int, Ns...>) {
    RunStatus status;
    ((n_ == Ns + 3 ? (status = RunAdrc<Ns + 3>(sink), true) : false) || ...);
    return status;
  }
  (std::make_integer_sequence<int, kMaxObserverStates - 2>{});
}

template <int N, typename Sink>
RunStatus Simulator::RunAdrc(Sink& sink) const {
  const AdrcOptions& o = s_.controller.adrc;
  const double Ts = s_.sim.Ts;
  const long K = s_.sim.steps();
  ReferenceSequence reference(s_.reference, Ts);
  const bool noisy = s_.noise.enabled();
  const bool rotated = s_.controller.mapping == InputMapping::kRotated;
  Rng rng(s_.noise.seed);

  // Steps 2, 3 and 5 are the embeddable controller's (runtime/adrc_controller.h),
  // sized for N states: what is tuned here is what is deployed. It runs the
  // time update of period k at the start of period k + 1.
  runtime::AdrcController<double, N> controller(params_);
  PlantStepper plant(s_.plant, *disturbance_, Ts, s_.sim.substeps, table_.get());
  StepSample smp;
  smp.x = s_.sim.initial_state;
  RunStatus status;
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * Ts;
    smp.k = k;
    smp.t = t;
    // 1. Measure.
    smp.y = Measure(smp.x, noisy, rng);
    // 2.–3. Measurement update, control law, mapping and limits.
    smp.ref = reference.At(k);
    // Noise-free, ψ_meas is ψ, whose sin/cos the plant step carried over.
    double cos_psi = 1.0, sin_psi = 0.0;
    if (rotated && !plant.CarriedHeading(t, smp.y[2], &cos_psi, &sin_psi)) {
      cos_psi = std::cos(smp.y[2]);
      sin_psi = std::sin(smp.y[2]);
    }
    controller.StepWithHeading(smp.y.data(), smp.ref.r.data(), smp.ref.rd.data(),
                               smp.ref.rdd.data(), cos_psi, sin_psi, smp.tau_b.data());
    for (int i = 0; i < 3; ++i) {
      smp.p_hat[i] = controller.position(i);
      smp.v_hat[i] = controller.velocity(i);
      smp.f_hat[i] = controller.disturbance(i);
      smp.u_applied[i] = controller.applied_virtual_input(i);
    }
    SampleDisturbance<Sink>(k, t, smp.u_applied, o.b0, &smp);
    sink(std::as_const(smp));
    ++status.samples;
    if (const RunFailure f = Check(smp); f != RunFailure::kNone) {
      status.stable = false;
      status.failure = f;
      status.t_fail = t;
      return status;
    }
    if (k == K) break;
    // 4. Plant over [t_k, t_k+1); 5. is the controller's next Step.
    smp.x = plant.Step(t, smp.x, smp.tau_b);
  }
  return status;
}

// The step order of RunAdrc (equations.md §9), with the PID of §15 on the
// measured y_k in place of the observer and law: measure, U_k, map and
// limit from τ_k−1, sink, check, plant step, then (15.3) with U_applied,k.
template <typename Sink>
RunStatus Simulator::RunPid(Sink& sink) const {
  const double Ts = s_.sim.Ts;
  const long K = s_.sim.steps();
  ReferenceSequence reference(s_.reference, Ts);
  const Eigen::Vector3d mass(s_.nominal.m11, s_.nominal.m22, s_.nominal.m33);
  const InputMapper mapper(s_.controller.mapping, mass, s_.controller.Limits(), Ts);
  const bool noisy = s_.noise.enabled();
  Rng rng(s_.noise.seed);
  std::array<ChannelPid, 3> pid = pids_;
  PlantStepper plant(s_.plant, *disturbance_, Ts, s_.sim.substeps, table_.get());
  StepSample smp;
  smp.x = s_.sim.initial_state;
  RunStatus status;
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * Ts;
    smp.k = k;
    smp.t = t;
    smp.y = Measure(smp.x, noisy, rng);
    smp.ref = reference.At(k);
    Eigen::Vector3d u;
    for (int i = 0; i < 3; ++i) {
      u[i] = pid[i].VirtualInput(smp.ref.r[i], smp.ref.rdd[i], smp.y[i]);
      smp.p_hat[i] = smp.y[i];
      smp.v_hat[i] = pid[i].velocity();
    }
    double cos_psi, sin_psi;
    const MappedInput in = plant.CarriedHeading(t, smp.y[2], &cos_psi, &sin_psi)
                               ? mapper.Map(u, cos_psi, sin_psi, smp.tau_b)
                               : mapper.Map(u, smp.y[2], smp.tau_b);
    smp.tau_b = in.tau_b;
    smp.u_applied = in.u_applied;
    // U is an acceleration: b0 = 1 in f = η̈ − b0 U_applied.
    SampleDisturbance<Sink>(k, t, smp.u_applied, 1.0, &smp);
    sink(std::as_const(smp));
    ++status.samples;
    if (const RunFailure f = Check(smp); f != RunFailure::kNone) {
      status.stable = false;
      status.failure = f;
      status.t_fail = t;
      return status;
    }
    if (k == K) break;
    smp.x = plant.Step(t, smp.x, smp.tau_b);
    for (int i = 0; i < 3; ++i) pid[i].Update(smp.u_applied[i]);
  }
  return status;
}

template <typename Sink>
RunStatus Simulator::RunOpenLoop(Sink& sink) const {
  const double Ts = s_.sim.Ts;
  const long K = s_.sim.steps();
  ReferenceSequence reference(s_.reference, Ts);
  const OpenLoopOptions& ol = s_.controller.open_loop;
  OpenLoopInput input =
      ol.schedule ? OpenLoopInput(*ol.schedule) : OpenLoopInput(ol.excitation, s_.sim.T);
  const bool noisy = s_.noise.enabled();
  Rng rng(s_.noise.seed);
  StepSample smp;
  smp.x = s_.sim.initial_state;
  RunStatus status;
  PlantStepper plant(s_.plant, *disturbance_, Ts, s_.sim.substeps, table_.get());
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * Ts;
    smp.k = k;
    smp.t = t;
    smp.y = Measure(smp.x, noisy, rng);
    smp.ref = reference.At(k);
    smp.tau_b = input.Evaluate(t);
    SampleDisturbance<Sink>(k, t, Eigen::Vector3d::Zero(), 1.0, &smp);
    sink(std::as_const(smp));
    ++status.samples;
    // Open loop has no tracking task: only finiteness and velocity count.
    if (!smp.x.allFinite() || !smp.tau_b.allFinite() ||
        (smp.x.tail<3>().array().abs() > s_.sim.velocity_bound).any()) {
      status.stable = false;
      status.failure = smp.x.allFinite() && smp.tau_b.allFinite() ? RunFailure::kVelocityBound
                                                                  : RunFailure::kNonFinite;
      status.t_fail = t;
      return status;
    }
    if (k == K) break;
    smp.x = plant.Step(t, smp.x, smp.tau_b);
  }
  return status;
}

}  // namespace usvtune
