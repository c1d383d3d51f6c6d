// Properties of the 3-DOF vessel model (equations.md §2, core/model/vessel_model.h):
// the equations written out by hand, energy conservation without damping,
// the skew-symmetry νᵀ C(ν) ν = 0, the steady surge speed, and the scalar
// templating (long double, and autodiff against finite differences).
#include "core/model/vessel_model.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

#include "core/model/random.h"
#include "core/model/rk4.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::RelNear;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The paper's masses with every damping coefficient zero (allowed by the
// templated functions; only Scenario validation insists on positive ones).
HullParams Undamped() {
  HullParams p = PaperHull();
  p.Xu = p.Yv = p.Nr = p.Xuu = p.Yvv = p.Nrr = 0.0;
  return p;
}

Vec6<double> FreeStep(const HullParams& p, const Vec6<double>& x, double h) {
  const Vec3<double> zero = Vec3<double>::Zero();
  auto f = [&](double, const Vec6<double>& s) { return VesselDerivative<double>(p, s, zero); };
  return Rk4Step(f, 0.0, x, h);
}

TEST(VesselModel, DerivativeMatchesSpecEquationsByHand) {
  // equations.md §2 written out: η̇ = J(ψ) ν, M ν̇ = τ − C(ν)ν − D(ν)ν with
  // C(ν)ν = [−m22 v r, m11 u r, (m22 − m11) u v], D(ν)ν with |·|· terms.
  const HullParams p = PaperHull();
  const double psi = 0.7, u = -0.4, v = 0.3, r = -0.25;
  const Vec6<double> x(1.0, -2.0, psi, u, v, r);
  const Vec3<double> tau(2.0, -1.0, 0.5);
  const double c = std::cos(psi), s = std::sin(psi);
  const double ex[6] = {
      c * u - s * v,
      s * u + c * v,
      r,
      (tau[0] + p.m22 * v * r - p.Xu * u - p.Xuu * std::abs(u) * u) / p.m11,
      (tau[1] - p.m11 * u * r - p.Yv * v - p.Yvv * std::abs(v) * v) / p.m22,
      (tau[2] - (p.m22 - p.m11) * u * v - p.Nr * r - p.Nrr * std::abs(r) * r) / p.m33};
  const Vec6<double> dx = VesselDerivative<double>(p, x, tau);
  // A handful of roundings on O(1) terms: 1e-14 of the largest term.
  constexpr double kTol = 1e-14;
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(RelNear(dx[i], ex[i], kTol, 10.0)) << "i = " << i;
}

TEST(VesselModel, CoriolisIsSkewSymmetric) {
  // νᵀ C(ν) ν = −m22 u v r + m11 u v r + (m22 − m11) u v r = 0; in floating
  // point each of the three products is rounded (≤ 3 ulp each) and the sum
  // twice, so |νᵀCν| ≤ 8 ε (m11 + m22 + |m22 − m11|) |u v r|.
  const HullParams p = Undamped();
  Rng rng(12345);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3<double> nu(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-5, 5));
    const double power = nu.dot(CoriolisPlusDamping(p, nu));
    const double bound =
        8.0 * kEps * (p.m11 + p.m22 + std::abs(p.m22 - p.m11)) * std::abs(nu[0] * nu[1] * nu[2]);
    ASSERT_LE(std::abs(power), bound) << "ν = " << nu.transpose();
  }
}

// Relative energy drift of RK4 at step h over T from ν0, D = 0, τ = 0.
double EnergyDrift(double h, double T, const Vec6<double>& x0, double* momentum_drift) {
  const HullParams p = Undamped();
  Vec6<double> x = x0;
  const long steps = std::lround(T / h);
  for (long k = 0; k < steps; ++k) x = FreeStep(p, x, h);
  const Vec3<double> nu0 = x0.tail<3>(), nu = x.tail<3>();
  // Second invariant of this Euler-top-like system: |M12 ν12|² (surge–sway
  // momentum), since d/dt (m11²u² + m22²v²) = 2 m11 m22 u v r (1 − 1) = 0.
  auto momentum = [&](const Vec3<double>& n) {
    return p.m11 * p.m11 * n[0] * n[0] + p.m22 * p.m22 * n[1] * n[1];
  };
  *momentum_drift = std::abs(momentum(nu) - momentum(nu0)) / momentum(nu0);
  return std::abs(KineticEnergy(p, nu) - KineticEnergy(p, nu0)) / KineticEnergy(p, nu0);
}

TEST(VesselModel, KineticEnergyConservedWithoutDampingToRk4Order) {
  const Vec6<double> x0(0.0, 0.0, 0.0, 1.0, 0.5, 0.8);
  const double T = 100.0;
  double m1 = 0, m2 = 0, m3 = 0;
  const double d1 = EnergyDrift(0.02, T, x0, &m1);
  const double d2 = EnergyDrift(0.01, T, x0, &m2);
  const double d3 = EnergyDrift(0.005, T, x0, &m3);
  // A priori bound: RK4's local error is ≈ (λh)⁵/5! of the state, λ the
  // fastest rate of the motion. With D = 0 the rates are the Coriolis ones,
  // |∂ν̇/∂ν| ≤ λ = max(m22/m11, m11/m22, |m22−m11|/m33)·|ν|_∞ ≈ 10.3 · 1 s⁻¹
  // here (dominated by (m22−m11)/m33 ≈ 10.3); over T/h steps the relative
  // energy error is at most 2 (T/h)(λh)⁵/120 = T λ⁵ h⁴/60.
  const HullParams p = Undamped();
  const double lambda = std::max({p.m22 / p.m11, p.m11 / p.m22, std::abs(p.m22 - p.m11) / p.m33}) *
                        x0.tail<3>().cwiseAbs().maxCoeff();
  auto bound = [&](double h) { return T * std::pow(lambda, 5) * std::pow(h, 4) / 60.0; };
  EXPECT_LT(d1, bound(0.02));
  EXPECT_LT(d2, bound(0.01));
  EXPECT_LT(d3, bound(0.005));
  // Order of the drift. The state error of RK4 is O(h⁴), but its energy
  // error per unit time is one order better: for the oscillator ẋ = iωx the
  // step factor R(iθ) = 1 − θ²/2 + θ⁴/24 − iθ(1 − θ²/6) has |R|² = 1 − θ⁶/72
  // + O(θ⁸), the θ⁴ term being a pure phase error, so the energy lost over
  // T/h steps is T ω⁶ h⁵ / 72: halving h divides the drift by 2⁵ = 32. This
  // top-like motion shows the same (measured 31.8 and 31.7). The next term
  // is O(λh) relative; accept 32 ± 20 %, which still excludes 16 (an
  // O(h⁴) drift) and 64.
  EXPECT_GT(d1 / d2, 26.0) << d1 << " " << d2;
  EXPECT_LT(d1 / d2, 38.0) << d1 << " " << d2;
  EXPECT_GT(d2 / d3, 26.0) << d2 << " " << d3;
  EXPECT_LT(d2 / d3, 38.0) << d2 << " " << d3;
  // The surge–sway momentum invariant obeys the same bound.
  EXPECT_LT(m2, bound(0.01));
  RecordProperty("energy_drift_h0.01", testing::Sci(d2));
  std::printf("energy drift h=0.02: %.3e  h=0.01: %.3e  h=0.005: %.3e  ratios %.2f %.2f\n", d1, d2,
              d3, d1 / d2, d2 / d3);
}

TEST(VesselModel, WithDampingEnergyDecreasesMonotonically) {
  // dE/dt = νᵀτ − νᵀD(ν)ν < 0 for τ = 0 and ν ≠ 0: every damping term is
  // dissipative. A sign error in any D term would make E grow somewhere.
  const HullParams p = PaperHull();
  Vec6<double> x(0, 0, 0, 1.0, -0.5, 0.8);
  const Vec3<double> zero = Vec3<double>::Zero();
  auto f = [&](double, const Vec6<double>& s) { return VesselDerivative<double>(p, s, zero); };
  double e = KineticEnergy(p, Vec3<double>(x.tail<3>()));
  for (int k = 0; k < 2000; ++k) {
    x = Rk4Step(f, 0.0, x, 0.01);
    const double e_next = KineticEnergy(p, Vec3<double>(x.tail<3>()));
    ASSERT_LT(e_next, e) << "step " << k;
    e = e_next;
  }
}

TEST(VesselModel, SteadySurgeSolvesQuadraticDamping) {
  // Constant τx, no disturbance: the steady u solves Xu u + Xuu u² = τx,
  // u* = (−Xu + √(Xu² + 4 Xuu τx)) / (2 Xuu), and v = r = 0, ψ = 0.
  const HullParams p = PaperHull();
  const double tau_x = 5.0;
  const double u_star = (-p.Xu + std::sqrt(p.Xu * p.Xu + 4.0 * p.Xuu * tau_x)) / (2.0 * p.Xuu);
  const Vec3<double> tau(tau_x, 0.0, 0.0);
  auto f = [&](double, const Vec6<double>& s) { return VesselDerivative<double>(p, s, tau); };
  Vec6<double> x = Vec6<double>::Zero();
  // Time constant at u*: m11 / (Xu + 2 Xuu u*) ≈ 4.2 s; 200 s is ≈ 48 time
  // constants, so the transient is e^{−48} ≈ 1e-21 of u*.
  const double h = 0.01;
  for (int k = 0; k < 20000; ++k) x = Rk4Step(f, k * h, x, h);
  // RK4 keeps a fixed point of f exactly; u* from the closed form carries a
  // few ulp of rounding (the √ and the cancellation −Xu + √…, a factor
  // √(Xu²+4Xuuτ)/(2Xuu u*) ≈ 1.5): 1e-13 relative.
  constexpr double kTol = 1e-13;
  EXPECT_TRUE(RelNear(x[3], u_star, kTol));
  EXPECT_EQ(x[4], 0.0);  // sway and yaw are never excited: exact zeros
  EXPECT_EQ(x[5], 0.0);
  EXPECT_EQ(x[2], 0.0);
  EXPECT_EQ(x[1], 0.0);
  std::printf("steady surge u* = %.15f, simulated %.15f\n", u_star, x[3]);
}

TEST(VesselModel, LongDoubleAgreesWithDouble) {
  const HullParams p = PaperHull();
  HullParamsT<long double> pl;
  for (int i = 0; i < HullParams::kSize; ++i) pl[i] = p[i];
  const Vec6<double> x(1.0, -2.0, 0.7, -0.4, 0.3, -0.25);
  const Vec3<double> tau(2.0, -1.0, 0.5);
  const Vec6<double> dx = VesselDerivative<double>(p, x, tau);
  const Vec6<long double> dxl = VesselDerivative<long double>(pl, x.cast<long double>().eval(),
                                                              tau.cast<long double>().eval());
  // Same formulas; the double result is within ~10 ulp of the largest term.
  constexpr double kTol = 1e-14;
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(RelNear(dx[i], dxl[i], kTol, 10.0)) << "i = " << i;
}

TEST(VesselModel, AutoDiffJacobianMatchesCentralDifferences) {
  // 18 inputs: x (6), τ (3), θ (9). The same template as the simulator, run
  // on Eigen's forward-mode AutoDiffScalar (a stand-in for ceres::Jet).
  using Grad = Eigen::Matrix<double, 18, 1>;
  using AD = Eigen::AutoDiffScalar<Grad>;
  const HullParams p = PaperHull();
  // Away from u = v = r = 0, where |·|· has no second derivative.
  const Vec6<double> x(1.0, -2.0, 0.7, -0.4, 0.3, -0.25);
  const Vec3<double> tau(2.0, -1.0, 0.5);
  Eigen::Matrix<double, 18, 1> z;
  z << x, tau;
  for (int i = 0; i < 9; ++i) z[9 + i] = p[i];

  auto eval = [](const Eigen::Matrix<double, 18, 1>& zz) {
    HullParams q;
    for (int i = 0; i < 9; ++i) q[i] = zz[9 + i];
    return VesselDerivative<double>(q, Vec6<double>(zz.head<6>()), Vec3<double>(zz.segment<3>(6)));
  };

  HullParamsT<AD> pa;
  Vec6<AD> xa;
  Vec3<AD> ta;
  for (int i = 0; i < 6; ++i) xa[i] = AD(z[i], 18, i);
  for (int i = 0; i < 3; ++i) ta[i] = AD(z[6 + i], 18, 6 + i);
  for (int i = 0; i < 9; ++i) pa[i] = AD(z[9 + i], 18, 9 + i);
  const Vec6<AD> dxa = VesselDerivative<AD>(pa, xa, ta);
  const Vec6<double> f0 = eval(z);

  for (int j = 0; j < 18; ++j) {
    // Central difference: truncation h²/6 |f'''| and rounding ε|f|/h; with
    // h = 1e-5 (1 + |z_j|) both are ≲ 1e-9 for these O(1…10) magnitudes,
    // so 1e-7 (1 + |J|) is a safe bound that still catches any wrong term.
    const double h = 1e-5 * (1.0 + std::abs(z[j]));
    Eigen::Matrix<double, 18, 1> zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    const Vec6<double> fd = (eval(zp) - eval(zm)) / (2.0 * h);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(dxa[i].value(), f0[i], 1e-15 * (1.0 + std::abs(f0[i])));
      const double jac = dxa[i].derivatives()[j];
      EXPECT_NEAR(jac, fd[i], 1e-7 * (1.0 + std::abs(jac)))
          << "∂ẋ" << i << "/∂z" << j << " autodiff " << jac << " vs FD " << fd[i];
    }
  }
  // One entry by hand: ∂u̇/∂Xuu = −|u|u / m11.
  EXPECT_NEAR(dxa[3].derivatives()[9 + 6], -std::abs(x[3]) * x[3] / p.m11, 1e-15);
}

}  // namespace
}  // namespace usvtune
