// Environmental disturbances (equations.md §3; core/model/disturbance.h, waves.h, wind.h):
// the sum of terms against hand computation (eq. (36) among them), the
// seeded JONSWAP wave train (determinism, bins, normalization, variance) and
// the wind force in hand-computed head, beam, tail and quartering cases.
#include "core/model/disturbance.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "core/model/waves.h"
#include "core/model/wind.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using std::numbers::pi;
using testing::RelNear;

// A few roundings on terms of magnitude ≤ `scale`: 1e-14 of it.
constexpr double kSumTol = 1e-14;

void ExpectVecNear(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double scale,
                   double tol = kSumTol) {
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(RelNear(got[i], want[i], tol, scale)) << "component " << i;
}

// ---------------------------------------------------------------------------
// DisturbanceSum.

TEST(DisturbanceSum, EmptyIsZero) {
  const DisturbanceSum none;
  EXPECT_EQ(none.Evaluate(3.0, 0.5, Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d::Zero());
  const DisturbanceSum also_none(std::vector<DisturbanceTerm>{});
  EXPECT_EQ(also_none.Evaluate(3.0, 0.5, Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d::Zero());
}

TEST(DisturbanceSum, PaperEquation36) {
  // d = [3 sin t, 3 sin(t − π/3), sin t + 3].
  SinusoidDisturbance sine;
  sine.amplitude = {3.0, 3.0, 1.0};
  sine.omega = {1.0, 1.0, 1.0};
  sine.phase = {0.0, -pi / 3.0, 0.0};
  const DisturbanceSum d({sine, BiasDisturbance{{0.0, 0.0, 3.0}}});
  for (double t : {0.0, 0.3, 1.0, 2.5, 17.0, 99.99}) {
    const Eigen::Vector3d want(3.0 * std::sin(t), 3.0 * std::sin(t - pi / 3.0), std::sin(t) + 3.0);
    // The disturbance does not depend on the state: any ψ, ν.
    ExpectVecNear(d.Evaluate(t, 0.7, Eigen::Vector3d(0.3, -0.1, 0.2)), want, 4.0);
  }
}

TEST(DisturbanceSum, SumsBiasSinusoidsAndPolynomials) {
  BiasDisturbance b1{{1.0, -2.0, 0.5}}, b2{{0.25, 0.0, -1.0}};
  SinusoidDisturbance s1;  // shares ω = 1 on DOF 0 with s2: one group
  s1.amplitude = {2.0, 0.0, 1.5};
  s1.omega = {1.0, 3.0, 0.5};
  s1.phase = {0.2, 0.0, -1.0};
  SinusoidDisturbance s2;
  s2.amplitude = {0.7, 1.1, 0.0};
  s2.omega = {1.0, 2.0, 0.5};
  s2.phase = {-2.0, 0.4, 0.0};
  PolynomialDisturbance p1;
  p1.d0 = {0.1, 0.2, 0.3};
  p1.d1 = {-0.05, 0.01, 0.0};
  p1.d2 = {0.001, 0.0, -0.002};
  PolynomialDisturbance p2;
  p2.d1 = {0.02, 0.0, 0.03};
  const DisturbanceSum d({b1, s1, p1, b2, s2, p2});
  for (double t : {0.0, 0.5, 3.0, 10.0, 42.0, 100.0}) {
    Eigen::Vector3d want = b1.value + b2.value;
    double scale = want.cwiseAbs().maxCoeff();
    for (const SinusoidDisturbance* s : {&s1, &s2})
      for (int i = 0; i < 3; ++i) {
        want[i] += s->amplitude[i] * std::sin(s->omega[i] * t + s->phase[i]);
        scale += s->amplitude[i];
      }
    for (const PolynomialDisturbance* p : {&p1, &p2}) {
      want += p->d0 + p->d1 * t + p->d2 * t * t;
      scale += (p->d0.cwiseAbs() + p->d1.cwiseAbs() * t + p->d2.cwiseAbs() * t * t).maxCoeff();
    }
    ExpectVecNear(d.Evaluate(t, 0.0, Eigen::Vector3d::Zero()), want, scale);
  }
}

TEST(DisturbanceSum, IncludesWindAndWaves) {
  WindOptions wind;
  wind.speed_m_s = 4.0;
  wind.direction_rad = 2.0;
  WaveOptions waves;
  waves.direction_rad = 0.6;
  waves.seed = 7;
  const BiasDisturbance bias{{0.5, -0.5, 0.1}};
  const DisturbanceSum d({bias, wind, waves});
  const WaveTrain train(waves);
  for (double t : {0.0, 1.3, 20.0}) {
    const double psi = 0.4 + 0.01 * t;
    const Eigen::Vector3d nu(0.8, -0.1, 0.05);
    const Eigen::Vector3d want = bias.value + WindForce(wind, psi, nu) + train.Force(t, psi);
    ExpectVecNear(d.Evaluate(t, psi, nu), want, 10.0);
  }
}

TEST(DisturbanceSum, AdvancedPhasorsMatchDirectSinusoids) {
  // The plant stepper reads sin/cos of every sinusoid group from Phasors at
  // the RK4 stage times t0, t0 + h/2, t0 + h, each advanced from the one
  // before by angle addition (Advance by FillPhasors at h/2) and chained
  // from one step to the next, instead of calling sin/cos. Each rotation
  // adds ≤ 2 ε of relative error, so after N chained steps (2N rotations)
  // the error is ≤ 4 N ε of the amplitude; 6 N ε leaves room for the
  // direct evaluation's own rounding: 1.5e-12 for N = 1000.
  SinusoidDisturbance s1;
  s1.amplitude = {3.0, 3.0, 1.0};
  s1.omega = {1.0, 1.0, 1.0};
  s1.phase = {0.0, -pi / 3.0, 0.0};
  SinusoidDisturbance s2;
  s2.amplitude = {0.5, 2.0, 0.25};
  s2.omega = {7.0, 0.3, 12.0};
  s2.phase = {1.0, 0.0, -0.5};
  const BiasDisturbance bias{{0.0, 0.0, 3.0}};
  const DisturbanceSum d({s1, s2, bias});
  ASSERT_TRUE(d.phasable());
  for (double h : {0.01, 1.0 / 30.0}) {
    DisturbanceSum::Phasors half, stage[3];
    d.FillPhasors(0.5 * h, &half);
    const double amp = 3.0 + 0.5 + 2.0 + 3.0;
    const int steps = 1000;
    const double tol = 6.0 * steps * 2.2e-16 * amp;
    double worst = 0;
    for (int k = 0; k < steps; ++k) {
      const double t0 = 5.0 + k * h;
      if (k == 0) {
        d.FillPhasors(t0, &stage[0]);
      } else {
        stage[0] = stage[2];
      }
      d.Advance(stage[0], half, &stage[1]);
      d.Advance(stage[1], half, &stage[2]);
      const double stage_t[3] = {t0, t0 + h / 2, t0 + h};
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d fast =
            d.Evaluate(stage_t[i], 1.0, 0.0, Eigen::Vector3d::Zero(), &stage[i]);
        const Eigen::Vector3d direct = d.Evaluate(stage_t[i], 0.0, Eigen::Vector3d::Zero());
        worst = std::max(worst, (fast - direct).cwiseAbs().maxCoeff());
        ASSERT_LE((fast - direct).cwiseAbs().maxCoeff(), tol) << "step " << k << " stage " << i;
      }
    }
    // Advancing in place (`to` is `from`) is the same operation.
    DisturbanceSum::Phasors in_place = stage[1];
    d.Advance(in_place, half, &in_place);
    for (int g = 0; g < 4; ++g) {  // the groups ω = 1, 7, 0.3, 12
      EXPECT_EQ(in_place.sin[g], stage[2].sin[g]) << "group " << g;
      EXPECT_EQ(in_place.cos[g], stage[2].cos[g]) << "group " << g;
    }
    std::printf("phasors (h = %.4f): worst |Δτ| over 1000 chained steps %.2e (bound %.2e)\n", h,
                worst, tol);
  }
}

// ---------------------------------------------------------------------------
// Waves. The JONSWAP shape is re-implemented here from equations.md §3, so that the
// core's is tested against it rather than against itself.

double Jonswap(double w, double wp, double gamma) {
  const double sigma = w <= wp ? 0.07 : 0.09;
  return std::pow(w, -5) * std::exp(-1.25 * std::pow(wp / w, 4)) *
         std::pow(gamma, std::exp(-(w - wp) * (w - wp) / (2 * sigma * sigma * wp * wp)));
}

// Simpson's rule of g on [a, b] with n (even) intervals.
template <typename G>
double Simpson(const G& g, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = g(a) + g(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * g(a + i * h);
  return s * h / 3.0;
}

TEST(Waves, SameSeedSameForceOtherSeedOtherForce) {
  WaveOptions o;
  o.seed = 42;
  const WaveTrain a(o), b(o);
  o.seed = 43;
  const WaveTrain c(o);
  int differ = 0;
  for (double t = 0.0; t < 30.0; t += 0.7) {
    EXPECT_EQ(a.Force(t, 0.3), b.Force(t, 0.3)) << "t = " << t;  // bit-identical
    differ += (a.Force(t, 0.3) - c.Force(t, 0.3)).norm() > 1e-3;
  }
  EXPECT_GE(differ, 40);  // of 43 samples: another seed is another sea state
  EXPECT_NE(a.omegas(), c.omegas());
}

TEST(Waves, FrequenciesLieInTheirBinsAndAmplitudesFollowTheSpectrum) {
  WaveOptions o;
  o.seed = 3;
  const WaveTrain w(o);
  const double wp = 2 * pi / o.tp_s;
  const double lo = 0.5 * wp, dw = 2.5 * wp / o.components;
  ASSERT_EQ(static_cast<int>(w.omegas().size()), o.components);
  ASSERT_EQ(static_cast<int>(w.amplitudes().size()), o.components);
  for (int j = 0; j < o.components; ++j) {
    const double om = w.omegas()[j];
    EXPECT_GE(om, lo + j * dw - 1e-12) << "bin " << j;
    EXPECT_LE(om, lo + (j + 1) * dw + 1e-12) << "bin " << j;
    // a_j = √(2 α S(ω_j) Δω): a product, a pow and a √, ≈ 1e-14 relative.
    EXPECT_TRUE(RelNear(w.amplitudes()[j], std::sqrt(2 * w.alpha() * Jonswap(om, wp, o.gamma) * dw),
                        1e-12L))
        << "bin " << j;
  }
  // Normalization 4 √m0 = Hs, m0 = α ∫ S dω; the shape is < 1e-12 of its
  // peak outside [0.2, 10] ω_p, and Simpson on 40,000 intervals is
  // converged to ≈ 1e-12 there: 1e-8 relative on α.
  const double m0_shape =
      Simpson([&](double x) { return Jonswap(x, wp, o.gamma); }, 0.2 * wp, 10 * wp, 40000);
  EXPECT_TRUE(RelNear(4 * std::sqrt(w.alpha() * m0_shape), o.hs_m, 1e-8L));
  EXPECT_TRUE(RelNear(JonswapShape(1.3 * wp, wp, o.gamma), Jonswap(1.3 * wp, wp, o.gamma), 1e-13L));
}

TEST(Waves, ElevationVarianceMatchesSpectrum) {
  WaveOptions o;  // defaults: Hs = 0.05 m, Tp = 1.5 s, γ = 3.3, 50 components
  const double wp = 2 * pi / o.tp_s;
  const double m0 = (o.hs_m / 4) * (o.hs_m / 4);
  const double lo = 0.5 * wp, hi = 3.0 * wp, dw = (hi - lo) / o.components;
  auto S = [&](double x) { return Jonswap(x, wp, o.gamma); };
  const double shape_total = Simpson(S, 0.2 * wp, 10 * wp, 40000);
  // Fraction of m0 that the bins [0.5, 3] ω_p cover: the head below 0.5 ω_p
  // is e^{−1.25·16} ≈ 2e-9 small; the ω⁻⁵ tail above 3 ω_p carries ≈ 1 %.
  const double fraction = Simpson(S, lo, hi, 40000) / shape_total;
  std::printf("fraction of m0 inside [0.5, 3] ω_p: %.5f\n", fraction);
  EXPECT_GT(fraction, 0.97);
  EXPECT_LT(fraction, 1.0);

  // Σ a_j²/2 = α Σ S(ω_j) Δω with ω_j uniform in bin j: an unbiased
  // stratified estimate of α ∫_band S, whose variance is
  //   Σ_j Δω² Var_{ω∈bin j} S(ω) · α²
  // (computed below by quadrature per bin).
  double var_sum = 0;
  for (int j = 0; j < o.components; ++j) {
    const double a = lo + j * dw, b = a + dw;
    const double mean = Simpson(S, a, b, 200) / dw;
    const double mean2 = Simpson([&](double x) { return S(x) * S(x); }, a, b, 200) / dw;
    var_sum += dw * dw * (mean2 - mean * mean);
  }
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    o.seed = seed;
    const WaveTrain w(o);
    const double alpha = m0 / shape_total;
    double half_sum = 0;
    for (double a : w.amplitudes()) half_sum += 0.5 * a * a;
    const double sigma_mc = alpha * std::sqrt(var_sum);
    // 4σ of a stratified-sampling estimate (a sum of 50 independent terms,
    // close to normal): a 1-in-16,000 draw would fail it.
    EXPECT_NEAR(half_sum, fraction * m0, 4 * sigma_mc) << "seed " << seed;

    // Mean of ζ² over N samples every dt: Σ a_j²/2 plus cross and
    // double-frequency terms whose sample mean is a geometric sum,
    // |mean_k cos(αk + φ)| ≤ min(1, 1/(N |sin(α/2)|)). The bound B below is
    // that inequality summed over the frequencies actually drawn.
    const double dt = 0.05;
    const long N = 40000;  // 2000 s
    double mean_sq = 0;
    for (long k = 0; k < N; ++k) {
      const double z = w.Elevation(k * dt);
      mean_sq += z * z;
    }
    mean_sq /= N;
    auto geo = [&](double alpha_rad) {
      return std::min(1.0, 1.0 / (N * std::abs(std::sin(alpha_rad / 2))));
    };
    const std::vector<double>& om = w.omegas();
    const std::vector<double>& am = w.amplitudes();
    double bound = 0;
    for (std::size_t i = 0; i < om.size(); ++i) {
      bound += 0.5 * am[i] * am[i] * geo(2 * om[i] * dt);
      for (std::size_t j = i + 1; j < om.size(); ++j)
        bound += am[i] * am[j] * (geo((om[i] - om[j]) * dt) + geo((om[i] + om[j]) * dt));
    }
    EXPECT_NEAR(mean_sq, half_sum, bound) << "seed " << seed;
    EXPECT_LT(bound, 0.05 * half_sum) << "window too short for the bound to mean anything";
    // Together: the sampled variance is m0 = (Hs/4)² times the covered
    // fraction, within the two tolerances above.
    EXPECT_NEAR(mean_sq / m0, fraction, (4 * sigma_mc + bound) / m0) << "seed " << seed;
    std::printf(
        "seed %llu: mean ζ² / m0 = %.4f, Σa²/2 / m0 = %.4f, expected %.4f ± %.4f (MC) "
        "± %.4f (window)\n",
        static_cast<unsigned long long>(seed), mean_sq / m0, half_sum / m0, fraction,
        4 * sigma_mc / m0, bound / m0);
  }
}

TEST(Waves, ForceDirectionFactors) {
  // τ_wave = ζ(t) [K_x cos β_r, K_y sin β_r, K_n sin 2β_r], β_r = β_wave − ψ.
  WaveOptions o;
  o.seed = 9;
  o.direction_rad = 1.1;
  o.gain = {240.0, 200.0, 24.0};
  const WaveTrain w(o);
  for (double t : {0.0, 2.0, 7.5}) {
    for (double psi : {0.0, 1.1, -0.8, 3.0}) {
      const double z = w.Elevation(t), br = o.direction_rad - psi;
      const Eigen::Vector3d want(z * 240.0 * std::cos(br), z * 200.0 * std::sin(br),
                                 z * 24.0 * std::sin(2 * br));
      ExpectVecNear(w.Force(t, psi), want, 240.0 * std::abs(z) + 1e-300);
    }
  }
  // Head-on (β_r = 0): surge only. sin β_r = sin β cos ψ − cos β sin ψ with
  // ψ = β cancels exactly when both products are rounded; a build that fuses
  // them (GCC 12 forms vfmsubadd under -march=native even with
  // -ffp-contract=off) leaves the rounding error of one product, below
  // 2^-53 |sin β cos β| ≤ ε/4. So |F_y| ≤ K_y |ζ| ε/4 and |F_n| ≤ 2 K_n |ζ| ε/4.
  const Eigen::Vector3d head = w.Force(2.0, o.direction_rad);
  const double eps = std::numeric_limits<double>::epsilon();
  const double z2 = std::abs(w.Elevation(2.0));
  EXPECT_LE(std::abs(head[1]), 200.0 * z2 * eps / 4);
  EXPECT_LE(std::abs(head[2]), 2 * 24.0 * z2 * eps / 4);
  EXPECT_DOUBLE_EQ(head[0], 240.0 * w.Elevation(2.0));
}

// ---------------------------------------------------------------------------
// Wind, equations.md §3 defaults: ρ_a = 1.226, c_x = 0.5, c_y = 0.7, c_n = 0.1,
// L = 1.255 m, A_F = 0.03 m², A_L = 0.1 m². β_w is the direction the wind
// blows towards. With V_w = 5 m/s, q = ½ ρ_a V² = 15.325 Pa.

constexpr double kWindTol = 1e-12;  // hand values carry 5+ exact digits; ulp-level rounding

WindOptions Wind(double speed, double direction) {
  WindOptions w;
  w.speed_m_s = speed;
  w.direction_rad = direction;
  return w;
}

TEST(Wind, HeadWindPushesAstern) {
  // ψ = 0, wind blowing towards −x (β_w = π): u_rw = V, v_rw = 0, γ = 0,
  // τ = q [−c_x A_F, 0, 0] = [−0.5 · 0.03 · 15.325, 0, 0].
  const Eigen::Vector3d tau = WindForce(Wind(5.0, pi), 0.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(tau[0], -0.229875, kWindTol);
  EXPECT_NEAR(tau[1], 0.0, kWindTol);
  EXPECT_NEAR(tau[2], 0.0, kWindTol);
  // Moving ahead at 1 m/s into it: V_rw = 6, q = 22.068.
  const Eigen::Vector3d moving = WindForce(Wind(5.0, pi), 0.0, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_NEAR(moving[0], -0.5 * 0.03 * 22.068, kWindTol);
  // A yaw rate does not enter (the model has no rotational relative wind).
  EXPECT_EQ(WindForce(Wind(5.0, pi), 0.0, Eigen::Vector3d(1.0, 0.0, 0.7)), moving);
}

TEST(Wind, TailWindPushesAhead) {
  // Heading ψ = π/2, wind towards +y (β_w = π/2): from astern. u_rw = −V,
  // γ = −atan2(0, −V) = ∓π, cos γ = −1: τ = [+c_x A_F q, 0, 0].
  const Eigen::Vector3d tau = WindForce(Wind(5.0, pi / 2), pi / 2, Eigen::Vector3d::Zero());
  EXPECT_NEAR(tau[0], 0.229875, kWindTol);
  EXPECT_NEAR(tau[1], 0.0, kWindTol);
  EXPECT_NEAR(tau[2], 0.0, kWindTol);
}

TEST(Wind, BeamWindPushesSideways) {
  // ψ = 0, wind towards +y (β_w = π/2): u_rw = 0, v_rw = −V, γ = π/2,
  // τ = q [0, c_y A_L, c_n A_L L sin π] = [0, 0.7 · 0.1 · 15.325, 0].
  const Eigen::Vector3d tau = WindForce(Wind(5.0, pi / 2), 0.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(tau[0], 0.0, kWindTol);
  EXPECT_NEAR(tau[1], 1.07275, kWindTol);
  EXPECT_NEAR(tau[2], 0.0, kWindTol);
  // From the other side: towards −y.
  const Eigen::Vector3d other = WindForce(Wind(5.0, -pi / 2), 0.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(other[1], -1.07275, kWindTol);
}

TEST(Wind, QuarteringWindHasYawMoment) {
  // ψ = 0, wind towards 5π/4, i.e. coming from the (+x, +y) quadrant:
  // u_rw = v_rw = V/√2, γ = −π/4, V_rw = V:
  //   τ = q [−c_x A_F/√2, −c_y A_L/√2, −c_n A_L L].
  const double q = 15.325, r2 = std::sqrt(0.5);
  const Eigen::Vector3d tau = WindForce(Wind(5.0, 5 * pi / 4), 0.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(tau[0], -0.5 * 0.03 * q * r2, kWindTol);
  EXPECT_NEAR(tau[1], -0.7 * 0.1 * q * r2, kWindTol);
  EXPECT_NEAR(tau[2], -0.1 * 0.1 * 1.255 * q, kWindTol);
  // Only β_w − ψ matters: rotate both.
  for (double d : {0.3, -2.0, 7.0}) {
    const Eigen::Vector3d rot = WindForce(Wind(5.0, 5 * pi / 4 + d), d, Eigen::Vector3d::Zero());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(rot[i], tau[i], 1e-14 * 10) << "shift " << d;
  }
  // Calm air: only the vessel's own motion (u = 2 → head wind of 2 m/s).
  const Eigen::Vector3d calm = WindForce(Wind(0.0, 0.0), 0.0, Eigen::Vector3d(2.0, 0.0, 0.0));
  EXPECT_NEAR(calm[0], -0.5 * 0.03 * 0.5 * 1.226 * 4.0, kWindTol);
}

}  // namespace
}  // namespace usvtune
