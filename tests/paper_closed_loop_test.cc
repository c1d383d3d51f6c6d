// Closed loop on configs/paper.json, all six observer variants.
//
// The paper claims HESO < GESO < LESO in steady-state max |e| (Table 3). At
// the shipped gains (ω0 = 10, ωc = 2, ωd = 1, which the paper does not give)
// this does not hold as stated, and these tests pin what happens instead and
// why (numbers in benchmarks/RESULTS.md):
//
// 1. From the paper's initial state (y starts 10 m off), GESO, NGESO and
//    NHESO leave the tracking-error bound (|e_ψ| > π) after 1.3–1.6 s.
//    The design is not unstable: each linearized discrete channel loop
//    (double integrator with the ×1.2 mass mismatch, the observer, the law)
//    has spectral radius < 1. The cause is the yaw channel's nonlinear
//    coupling during the 10 m sway transient: the Munk moment
//    (m22 − m11) u v / m33 (m33 = 0.78 kg m² is tiny) reaches hundreds of
//    rad/s² and the higher-order observers' peaking drives ψ round.
// 2. Started on the reference, all six are stable and the paper's ordering
//    holds in every channel, for the plain and for the N-variants.
// 3. HESO's error has a floor ≈ 1.3e-4 m in x that does not move with ω0
//    and scales with Ts: U_k = −f̂_k is held over [t_k, t_k+1) while f
//    keeps moving, which leaves an effective disturbance of ≈ ḟ Ts / 2. At
//    high ω0, GESO goes below that floor.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/control/linear_analysis.h"
#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/config_reader.h"

namespace usvtune {
namespace {

const ObserverKind kAll[] = {ObserverKind::kLeso,  ObserverKind::kGeso,  ObserverKind::kHeso,
                             ObserverKind::kNleso, ObserverKind::kNgeso, ObserverKind::kNheso};

std::string PaperConfig() { return std::string(USVTUNE_SOURCE_DIR) + "/configs/paper.json"; }

struct Outcome {
  RunSummary summary;
  double max_abs_fhat_n = 0.0;  // largest yaw disturbance estimate [rad/s²]
};

Outcome RunPaper(ObserverKind kind, std::vector<std::string> overrides = {}) {
  overrides.push_back(std::string("controller.observer=") + ObserverName(kind));
  const LoadedConfig cfg = LoadConfigFile(PaperConfig(), overrides);
  const Simulator sim(cfg.scenario);
  const SimOptions& o = cfg.scenario.sim;
  MetricsAccumulator acc(o.Ts, o.steps(), cfg.steady_start);
  Outcome out;
  const RunStatus st = sim.Run([&](const StepSample& s) {
    acc(s);
    out.max_abs_fhat_n = std::max(out.max_abs_fhat_n, std::abs(s.f_hat[2]));
  });
  out.summary = acc.Finish(st);
  return out;
}

const std::string kStartOnReference =
    "sim.initial_state=[0, 10, 0.09999833334166665, 0.5, 0, 0]";  // r(0), ṙ(0)

double MaxE(const Outcome& o, int ch) { return o.summary.channel[ch].max_steady_error; }

TEST(PaperClosedLoop, ShippedGainsFromThePaperStart) {
  for (ObserverKind k : kAll) {
    const Outcome o = RunPaper(k);
    const bool expect_stable =
        k == ObserverKind::kLeso || k == ObserverKind::kHeso || k == ObserverKind::kNleso;
    EXPECT_EQ(o.summary.status.stable, expect_stable) << ObserverName(k);
    if (!expect_stable) {
      EXPECT_EQ(o.summary.status.failure, RunFailure::kErrorBound) << ObserverName(k);
      EXPECT_GT(o.summary.status.t_fail, 1.0) << ObserverName(k);
      EXPECT_LT(o.summary.status.t_fail, 2.0) << ObserverName(k);
    }
  }
  const Outcome leso = RunPaper(ObserverKind::kLeso), heso = RunPaper(ObserverKind::kHeso);
  const Outcome nleso = RunPaper(ObserverKind::kNleso);
  for (int ch = 0; ch < 3; ++ch) {
    // HESO models the sinusoid, LESO only a constant: ≥ 10× apart.
    EXPECT_LT(10.0 * MaxE(heso, ch), MaxE(leso, ch)) << "channel " << ch;
    EXPECT_LT(10.0 * MaxE(heso, ch), MaxE(nleso, ch)) << "channel " << ch;
  }
}

TEST(PaperClosedLoop, LinearizedChannelLoopsAreStableAtTheShippedGains) {
  const LoadedConfig cfg = LoadConfigFile(PaperConfig());
  const double Ts = cfg.scenario.sim.Ts;
  const double kappa = cfg.scenario.nominal.m11 / cfg.scenario.plant.m11;  // 1/1.2
  ASSERT_NEAR(kappa, 1.0 / 1.2, 1e-12);
  const ChannelLaw law = ChannelLaw::FromBandwidth(2.0, 1.0, true);
  // Without mismatch the loop separates: its spectral radius is that of the
  // sampled PD loop Φ − Γ K (the observer's β = e^{−ω0 Ts} ≈ 0.905 is
  // smaller), which checks the closed-loop matrix itself.
  Eigen::Matrix2d pd;
  pd << 1.0 - 0.5 * Ts * Ts * law.kp, Ts - 0.5 * Ts * Ts * law.kd, -Ts * law.kp, 1.0 - Ts * law.kd;
  const double rho_pd = pd.eigenvalues().cwiseAbs().maxCoeff();
  for (ObserverKind k : kAll) {
    ObserverSpec spec;
    spec.kind = k;
    for (ObserverForm form : {ObserverForm::kCurrent, ObserverForm::kPredictive}) {
      const DiscreteEso<double> eso = DesignDiscreteEso<double>(spec, 10.0, Ts, form);
      const double rho = SpectralRadius(ChannelClosedLoop(eso, spec, law, kappa, Ts));
      EXPECT_LT(rho, 0.99) << ObserverName(k);
      if (!IsIntegralVariant(k)) {
        // A double eigenvalue scatters by √ε ≈ 1.5e-8.
        EXPECT_NEAR(SpectralRadius(ChannelClosedLoop(eso, spec, law, 1.0, Ts)), rho_pd, 1e-6)
            << ObserverName(k);
      }
    }
  }
}

TEST(PaperClosedLoop, TheFailureIsTheYawTransientOfTheTenMetreStart) {
  const Outcome from_paper = RunPaper(ObserverKind::kGeso);
  const Outcome on_ref = RunPaper(ObserverKind::kGeso, {kStartOnReference});
  EXPECT_FALSE(from_paper.summary.status.stable);
  EXPECT_TRUE(on_ref.summary.status.stable);
  // Hundreds of rad/s² against a few (eq. (36) gives (1 + 3)/0.94 ≈ 4).
  EXPECT_GT(from_paper.max_abs_fhat_n, 100.0);
  EXPECT_LT(on_ref.max_abs_fhat_n, 10.0);
  // More observer bandwidth rides the transient out.
  EXPECT_TRUE(RunPaper(ObserverKind::kGeso, {"controller.omega0=20"}).summary.status.stable);
}

TEST(PaperClosedLoop, StartedOnTheReferenceThePaperOrderingHolds) {
  std::vector<Outcome> o;
  for (ObserverKind k : kAll) {
    o.push_back(RunPaper(k, {kStartOnReference}));
    ASSERT_TRUE(o.back().summary.status.stable) << ObserverName(k);
  }
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_LT(MaxE(o[2], ch), MaxE(o[1], ch)) << "HESO < GESO, channel " << ch;
    EXPECT_LT(MaxE(o[1], ch), MaxE(o[0], ch)) << "GESO < LESO, channel " << ch;
    EXPECT_LT(MaxE(o[5], ch), MaxE(o[4], ch)) << "NHESO < NGESO, channel " << ch;
    EXPECT_LT(MaxE(o[4], ch), MaxE(o[3], ch)) << "NGESO < NLESO, channel " << ch;
  }
}

TEST(PaperClosedLoop, HesoHasASamplingFloorThatGesoGoesBelowAtHighBandwidth) {
  // Floor estimate for x: f_x ≈ 3 sin t / m11 (m11 = 1.2 × 21.8), so the
  // held input leaves ≈ ḟ Ts / 2 = (3 / 26.16)(0.01 / 2) ≈ 5.7e-4 m/s² at
  // 1 rad/s, which the loop 1/(s² + 2ωc s + ωc²), |·| = 1/5 at s = j,
  // turns into ≈ 1.15e-4 m. Coupling adds a little; allow 0.8–1.3×.
  const double floor_x = (3.0 / 26.16) * 0.005 / 5.0;
  std::vector<double> ex;
  std::vector<Outcome> heso;
  for (const char* w0 : {"controller.omega0=10", "controller.omega0=20", "controller.omega0=40"}) {
    heso.push_back(RunPaper(ObserverKind::kHeso, {w0}));
    ASSERT_TRUE(heso.back().summary.status.stable);
    ex.push_back(MaxE(heso.back(), 0));
    EXPECT_GT(ex.back(), 0.8 * floor_x) << w0;
    EXPECT_LT(ex.back(), 1.3 * floor_x) << w0;
  }
  EXPECT_NEAR(ex[0] / ex[2], 1.0, 0.02);  // ω0 does not move it
  const Outcome fine = RunPaper(ObserverKind::kHeso, {"sim.Ts=0.001"});
  ASSERT_TRUE(fine.summary.status.stable);
  EXPECT_NEAR(ex[0] / MaxE(fine, 0), 10.0, 1.5);  // ∝ Ts
  const Outcome geso20 = RunPaper(ObserverKind::kGeso, {"controller.omega0=20"});
  ASSERT_TRUE(geso20.summary.status.stable);
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_LT(MaxE(geso20, ch), MaxE(heso[1], ch)) << "GESO < HESO at ω0 = 20, channel " << ch;
}

}  // namespace
}  // namespace usvtune
