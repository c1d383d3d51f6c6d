// The embeddable runtime (runtime/, docs/runtime.md) against the simulator
// and the design:
//   - fed the simulator's logged measurements and references, a separate
//     AdrcController<double> reproduces the logged τ and f̂ on every
//     variant and both forms, with and without the limits binding;
//   - in float it closes the paper-scenario loop stably, within a derived
//     distance of the double loop;
//   - the parameters it is given put every eigenvalue of its error dynamics
//     at β = e^{−ω0 Ts}.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/plant_stepper.h"
#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "runtime/adrc_controller.h"
#include "testing/paper_on_reference.h"
#include "testing/test_util.h"
#include "testing/variant_forms.h"

namespace usvtune {
namespace {

using testing::CharPoly;
using testing::RelNear;
using testing::RepeatedRootPoly;

using Config = testing::VariantForm;
using testing::AllVariantForms;
using testing::VariantFormTestName;

// The paper scenario (masses ×1.2, eq. (36) disturbance) for one variant and
// form, started on the reference: from the paper's 10 m sway offset GESO,
// NGESO and NHESO leave the error bound within 2 s (paper_closed_loop_test),
// and every variant should be compared over the whole 100 s.
Scenario OnReference(const Config& c) {
  Scenario s = testing::PaperScenarioOnReference(c.kind);
  s.controller.adrc.form = c.form;
  return s;
}

std::array<DiscreteEso<double>, 3> Designs(const Simulator& sim) {
  return {sim.design(0), sim.design(1), sim.design(2)};
}

class RuntimeVsSimulator : public ::testing::TestWithParam<Config> {
 protected:
  // Runs the simulator, then replays its logged y_k and reference through a
  // fresh runtime controller (default capacity, its own cos/sin of ψ_meas)
  // and compares τ_k and f̂_k channel by channel.
  // Returns the number of samples where some |τ_i| sits on its limit.
  long Compare(const Scenario& s) {
    const Simulator sim(s);
    std::vector<StepSample> log;
    log.reserve(static_cast<std::size_t>(s.sim.steps()) + 1);
    const RunStatus st = sim.Run([&](const StepSample& x) { log.push_back(x); });
    EXPECT_TRUE(st.stable) << RunFailureName(st.failure) << " at t = " << st.t_fail;
    EXPECT_EQ(log.size(), static_cast<std::size_t>(s.sim.steps()) + 1);
    long on_limit = 0;
    if (s.controller.tau_max)
      for (const StepSample& x : log)
        on_limit += (x.tau_b.cwiseAbs() - *s.controller.tau_max).maxCoeff() >= 0.0;

    runtime::AdrcController<double> controller(AdrcRuntimeParams(s, Designs(sim)));
    std::vector<std::array<double, 3>> tau(log.size()), f_hat(log.size());
    for (std::size_t k = 0; k < log.size(); ++k) {
      const StepSample& x = log[k];
      controller.Step(x.y.data(), x.ref.r.data(), x.ref.rd.data(), x.ref.rdd.data(), tau[k].data());
      for (int i = 0; i < 3; ++i) f_hat[k][i] = controller.disturbance(i);
    }
    // Both run the same instructions except that the simulator takes cos and
    // sin of ψ_meas from its plant step (≤ 1e-14 off, plant_stepper.h) and
    // the replay computes them: τ differs by that relative amount, which
    // reaches the observer through U_applied only when a limit clips, and a
    // stable observer does not amplify it. 1e-12 of each channel's largest
    // |τ| (|f̂|) over the run, norm-relative because τ crosses zero.
    constexpr double kRel = 1e-12;
    for (int i = 0; i < 3; ++i) {
      double tau_scale = 0.0, f_scale = 0.0, worst_tau = 0.0, worst_f = 0.0;
      for (std::size_t k = 0; k < log.size(); ++k) {
        tau_scale = std::max(tau_scale, std::abs(log[k].tau_b[i]));
        f_scale = std::max(f_scale, std::abs(log[k].f_hat[i]));
      }
      for (std::size_t k = 0; k < log.size(); ++k) {
        worst_tau = std::max(worst_tau, std::abs(tau[k][i] - log[k].tau_b[i]));
        worst_f = std::max(worst_f, std::abs(f_hat[k][i] - log[k].f_hat[i]));
      }
      EXPECT_LE(worst_tau, kRel * tau_scale) << "channel " << i << " τ, scale " << tau_scale;
      EXPECT_LE(worst_f, kRel * f_scale) << "channel " << i << " f̂, scale " << f_scale;
      EXPECT_GT(tau_scale, 0.0);
      RecordProperty("worst_tau_rel_" + std::to_string(i), testing::Sci(worst_tau / tau_scale));
    }
    return on_limit;
  }
};

TEST_P(RuntimeVsSimulator, ReproducesLoggedTauAndFhat) { Compare(OnReference(GetParam())); }

// Limits that bind (the values of no_allocation_test's PID case, below
// what the paper's disturbance asks for), so that U_applied ≠ U reaches the
// observer, and noise, so that cos/sin of ψ_meas are computed in both.
TEST_P(RuntimeVsSimulator, ReproducesWithLimitsAndNoise) {
  Scenario s = OnReference(GetParam());
  s.controller.tau_max = Eigen::Vector3d(8.0, 8.0, 5.0);
  s.controller.tau_rate_max = Eigen::Vector3d(80.0, 80.0, 50.0);
  s.noise.std = Eigen::Vector3d(1e-3, 1e-3, 1e-4);
  s.noise.seed = 5;
  EXPECT_GT(Compare(s), 0) << "no sample on the limit: the clipping path was not compared";
}

INSTANTIATE_TEST_SUITE_P(AllVariants, RuntimeVsSimulator, ::testing::ValuesIn(AllVariantForms()),
                         VariantFormTestName);

// The simulator's loop (equations.md §9.2), noise-free, with the controller
// in Real: the plant stays double, the controller sees y and r rounded to
// Real and its τ widened back. Returns the state x_k of every sample, and
// whether every state stayed finite.
template <typename Real>
struct LoopResult {
  bool finite = true;
  std::vector<State6> x;
};

template <typename Real>
runtime::AdrcParams<Real> Cast(const runtime::AdrcParams<double>& p) {
  runtime::AdrcParams<Real> q;
  q.Ts = static_cast<Real>(p.Ts);
  q.mapping = p.mapping;
  for (int c = 0; c < 3; ++c) {
    const auto& a = p.channel[c];
    auto& b = q.channel[c];
    b.observer.form = a.observer.form;
    b.observer.n = a.observer.n;
    for (int i = 0; i < runtime::kMaxStates; ++i) {
      b.observer.Bd[i] = static_cast<Real>(a.observer.Bd[i]);
      b.observer.L[i] = static_cast<Real>(a.observer.L[i]);
      for (int j = 0; j < runtime::kMaxStates; ++j)
        b.observer.Ad[i][j] = static_cast<Real>(a.observer.Ad[i][j]);
    }
    b.observer.output_index = a.observer.output_index;
    b.observer.p_index = a.observer.p_index;
    b.observer.v_index = a.observer.v_index;
    b.observer.f_index = a.observer.f_index;
    b.observer.integral = a.observer.integral;
    b.kp = static_cast<Real>(a.kp);
    b.kd = static_cast<Real>(a.kd);
    b.b0 = static_cast<Real>(a.b0);
    b.feedforward = a.feedforward;
    b.mass = static_cast<Real>(a.mass);
    b.saturate = a.saturate;
    b.tau_max = static_cast<Real>(a.tau_max);
    b.rate_limit = a.rate_limit;
    b.tau_rate_max = static_cast<Real>(a.tau_rate_max);
  }
  return q;
}

template <typename Real>
LoopResult<Real> RunLoop(const Scenario& s, const runtime::AdrcParams<double>& params) {
  const DisturbanceSum disturbance(s.disturbances);
  PlantStepper plant(s.plant, disturbance, s.sim.Ts, s.sim.substeps);
  const Reference reference(s.reference);
  runtime::AdrcController<Real> controller(Cast<Real>(params));
  LoopResult<Real> out;
  State6 x = s.sim.initial_state;
  const long K = s.sim.steps();
  out.x.reserve(static_cast<std::size_t>(K) + 1);
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * s.sim.Ts;
    const ReferenceSample ref = reference.Evaluate(t);
    Real y[3], r[3], rd[3], rdd[3], tau[3];
    for (int i = 0; i < 3; ++i) {
      y[i] = static_cast<Real>(x[i]);
      r[i] = static_cast<Real>(ref.r[i]);
      rd[i] = static_cast<Real>(ref.rd[i]);
      rdd[i] = static_cast<Real>(ref.rdd[i]);
    }
    controller.Step(y, r, rd, rdd, tau);
    out.x.push_back(x);
    if (!x.allFinite()) {
      out.finite = false;
      return out;
    }
    if (k == K) break;
    x = plant.Step(t, x, Eigen::Vector3d(tau[0], tau[1], tau[2]));
  }
  return out;
}

// The same loop in double is the simulator's (a third path to the same
// numbers), and in float it stays within a bound of it.
class RuntimeFloat : public ::testing::TestWithParam<Config> {};

TEST_P(RuntimeFloat, PaperLoopStableAndNearDouble) {
  const Scenario s = OnReference(GetParam());
  const Simulator sim(s);
  std::vector<StepSample> log;
  log.reserve(static_cast<std::size_t>(s.sim.steps()) + 1);
  ASSERT_TRUE(sim.Run([&](const StepSample& x) { log.push_back(x); }).stable);
  const runtime::AdrcParams<double> params = AdrcRuntimeParams(s, Designs(sim));

  const LoopResult<double> d = RunLoop<double>(s, params);
  ASSERT_TRUE(d.finite);
  ASSERT_EQ(d.x.size(), log.size());
  double worst_d = 0.0;
  for (std::size_t k = 0; k < log.size(); ++k)
    worst_d = std::max(worst_d, (d.x[k] - log[k].x).head<3>().cwiseAbs().maxCoeff());
  // Same operations but cos/sin of ψ computed instead of carried (1e-14),
  // through a stable loop: 1e-9 m is far above that and far below any
  // change of the controller.
  EXPECT_LE(worst_d, 1e-9) << "the double loop left the simulator's trajectory";

  const LoopResult<float> f = RunLoop<float>(s, params);
  ASSERT_TRUE(f.finite);
  ASSERT_EQ(f.x.size(), log.size());
  // The bound. Float rounds each number by ≤ ε_f |x| / 2 (ε_f = 1.2e-7).
  // The observer's states are of the size of the pose, |η| ≤ η_max (50 m
  // at the end of the paper's surge); a time update rounds each of the n
  // states by about n ε_f η_max, and the error dynamics (eigenvalues β)
  // add these up to 1 / (1 − β) of one step. The plant couples the
  // channels, so η_max of all three scales every channel. The N-variants
  // also round y_I and p_I, which grow like ∫ η dt (y_I,max, 2,500 m s):
  // an error δ in y_I taken over one step reads to the observer as a
  // position error δ / Ts, so each of the two adds ε_f y_I,max / (2 Ts).
  // A factor 5 on the first term and 2 on the second cover the rest of
  // the loop's gain (measured: ≤ 9e-5 m plain, ≤ 2.1e-2 m N-variants, with
  // bounds 1.6e-3 m and 6e-2 m); a float controller that diverged or
  // dropped a term is off by metres.
  const double eps_f = std::numeric_limits<float>::epsilon();
  const double beta = std::exp(-s.controller.adrc.omega0[0] * s.sim.Ts);
  double eta_max = 0.0, yi_max = 0.0, yi[3] = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < log.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      eta_max = std::max(eta_max, std::abs(log[k].y[i]));
      if (k > 0) yi[i] += 0.5 * s.sim.Ts * (log[k].y[i] + log[k - 1].y[i]);
      yi_max = std::max(yi_max, std::abs(yi[i]));
    }
  const int n = params.channel[0].observer.n;
  const bool integral = params.channel[0].observer.integral;
  const double tol =
      5.0 * n * eps_f * eta_max / (1.0 - beta) + (integral ? 2.0 * eps_f * yi_max / s.sim.Ts : 0.0);
  for (int i = 0; i < 3; ++i) {
    double worst = 0.0;
    for (std::size_t k = 0; k < log.size(); ++k)
      worst = std::max(worst, std::abs(f.x[k][i] - log[k].x[i]));
    EXPECT_LE(worst, tol) << "channel " << i << ": float loop vs double";
    RecordProperty("float_worst_" + std::to_string(i), testing::Sci(worst));
    RecordProperty("float_bound", testing::Sci(tol));
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, RuntimeFloat, ::testing::ValuesIn(AllVariantForms()),
                         VariantFormTestName);

// SPEC §14: the runtime parameters' A_d − L C A_d (current) or A_d − L C
// (predictive), rebuilt from the plain arrays, has characteristic polynomial
// (z − β)ⁿ. Tolerance as in eso_design_test (DiscreteDesign): norm-wise
// 1e-9 of (1 + β)ⁿ; a copy that dropped, transposed or mis-sized an entry
// moves a coefficient by O(Ts) or more.
TEST(RuntimeParams, ErrorDynamicsPolesAtBeta) {
  for (const Config& c : AllVariantForms()) {
    SCOPED_TRACE(::testing::PrintToString(c));
    const Scenario s = OnReference(c);
    const Simulator sim(s);
    const runtime::AdrcParams<double> p = AdrcRuntimeParams(s, Designs(sim));
    ASSERT_EQ(runtime::ValidateParams(p), nullptr);
    for (int ch = 0; ch < 3; ++ch) {
      const runtime::ObserverParams<double>& o = p.channel[ch].observer;
      const int n = o.n;
      MatX<long double> Ad(n, n), E(n, n);
      VecX<long double> L(n);
      for (int i = 0; i < n; ++i) {
        L[i] = o.L[i];
        for (int j = 0; j < n; ++j) Ad(i, j) = o.Ad[i][j];
      }
      Eigen::Matrix<long double, 1, Eigen::Dynamic> C =
          Eigen::Matrix<long double, 1, Eigen::Dynamic>::Zero(n);
      C[o.output_index] = 1.0L;
      if (o.form == runtime::ObserverForm::kCurrent) C = C * Ad;
      E = Ad - L * C;
      const long double beta = std::exp(-static_cast<long double>(s.controller.adrc.omega0[ch]) *
                                        static_cast<long double>(s.sim.Ts));
      const std::vector<long double> got = CharPoly(E);
      const std::vector<long double> want = RepeatedRootPoly(n, beta);
      const long double scale = std::pow(1.0L + beta, static_cast<long double>(n));
      for (int k = 0; k <= n; ++k)
        EXPECT_TRUE(RelNear(got[k], want[k], 1e-9L, scale)) << "channel " << ch << " z^" << k;
    }
  }
}

// ValidateParams names what is wrong.
TEST(RuntimeParams, ValidateNamesTheField) {
  const Scenario s = OnReference({ObserverKind::kHeso, ObserverForm::kCurrent});
  const Simulator sim(s);
  runtime::AdrcParams<double> p = AdrcRuntimeParams(s, Designs(sim));
  ASSERT_EQ(runtime::ValidateParams(p), nullptr);
  runtime::AdrcParams<double> q = p;
  q.Ts = 0.0;
  EXPECT_STREQ(runtime::ValidateParams(q), "Ts: must be > 0");
  q = p;
  q.channel[1].observer.n = runtime::kMaxStates + 1;
  EXPECT_NE(runtime::ValidateParams(q), nullptr);
  q = p;
  q.channel[2].observer.Ad[7][0] = 1.0;  // outside the 5 × 5 block of HESO
  EXPECT_NE(runtime::ValidateParams(q), nullptr);
  q = p;
  q.channel[0].mass = -1.0;
  EXPECT_STREQ(runtime::ValidateParams(q), "channel[].mass: must be > 0");
}

}  // namespace
}  // namespace usvtune
