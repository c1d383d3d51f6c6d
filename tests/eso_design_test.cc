// Observer design (equations.md §8, core/estimation/eso_design.h), stamped over every variant:
//   continuous: det(sI − (A − LC)) = (s + ω0)ⁿ, and L equals the closed forms;
//   discrete, both forms: det(zI − ErrorDynamics) = (z − β)ⁿ, β = e^{−ω0 Ts};
//   L agrees with the same design repeated in long double; L_p = A_d L_c;
//   the LESO model matches its hand-derived ZOH discretization.
// Coefficients are computed by Faddeev–LeVerrier in long double
// (testing/test_util.h), never from computed eigenvalues: an n-fold eigenvalue
// scatters by ≈ ε^{1/n}, which is the only tolerance the eigenvalue check
// gets.
#include "core/estimation/eso_design.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::Binomial;
using testing::CharPoly;
using testing::RelNear;
using testing::RepeatedRootPoly;

struct Variant {
  std::string name;
  ObserverSpec spec;
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.name; }

ObserverSpec Spec(ObserverKind kind, int geso_order = 3, std::vector<double> omegad = {1.0}) {
  ObserverSpec s;
  s.kind = kind;
  s.geso_order = geso_order;
  s.omegad = std::move(omegad);
  return s;
}

// The six variants of equations.md §8, then extra polynomial orders and a
// two-frequency harmonic model.
std::vector<Variant> AllVariants() {
  return {
      {"LESO", Spec(ObserverKind::kLeso)},
      {"GESO_m3", Spec(ObserverKind::kGeso, 3)},
      {"HESO_wd1", Spec(ObserverKind::kHeso, 3, {1.0})},
      {"NLESO", Spec(ObserverKind::kNleso)},
      {"NGESO_m3", Spec(ObserverKind::kNgeso, 3)},
      {"NHESO_wd1", Spec(ObserverKind::kNheso, 3, {1.0})},
      {"GESO_m1", Spec(ObserverKind::kGeso, 1)},
      {"GESO_m2", Spec(ObserverKind::kGeso, 2)},
      {"GESO_m4", Spec(ObserverKind::kGeso, 4)},
      {"HESO_wd1_2", Spec(ObserverKind::kHeso, 3, {1.0, 2.0})},
      {"NHESO_wd1_2", Spec(ObserverKind::kNheso, 3, {1.0, 2.0})},
  };
}

const double kOmega0[] = {2.0, 10.0, 30.0};
const double kTs[] = {0.001, 0.01, 0.05};

// 0.01 → "0p01": a short label for traces and case names.
std::string NameNum(double x) {
  std::string s = std::to_string(x);
  s.erase(s.find_last_not_of('0') + 1);
  for (char& c : s)
    if (c == '.') c = 'p';
  if (!s.empty() && s.back() == 'p') s.pop_back();
  return s;
}

// ---------------------------------------------------------------------------
// Continuous design.

class ContinuousDesign : public ::testing::TestWithParam<Variant> {};

TEST_P(ContinuousDesign, CharacteristicPolynomialIsBinomial) {
  const Variant& variant = GetParam();
  const EsoModel<double> m = ContinuousEsoModel<double>(variant.spec);
  const int n = static_cast<int>(m.A.rows());
  ASSERT_EQ(n, StateCount(variant.spec));
  for (double omega0 : kOmega0) {
    SCOPED_TRACE("ω0=" + NameNum(omega0));
    const VecX<double> L = ContinuousEsoGain<double>(variant.spec, omega0);
    MatX<long double> closed = m.A.cast<long double>();
    closed.col(0) -= L.cast<long double>();  // A − L C with C = e₀ᵀ
    const std::vector<long double> got = CharPoly(closed);
    const std::vector<long double> want = RepeatedRootPoly(n, -omega0);
    // All coefficients C(n,k) ω0^{n−k} are positive. L carries ≈ 1e-15
    // relative rounding, and each coefficient is a sum of products of L and
    // A entries, so 1e-9 relative is ample while a wrong gain is off by O(1).
    constexpr long double kTol = 1e-9L;
    for (int k = 0; k <= n; ++k)
      EXPECT_TRUE(RelNear(got[k], want[k], kTol)) << variant.name << " coefficient of s^" << k;
  }
}

TEST_P(ContinuousDesign, GainAgreesWithLongDouble) {
  const Variant& variant = GetParam();
  for (double omega0 : kOmega0) {
    SCOPED_TRACE("ω0=" + NameNum(omega0));
    const VecX<double> L = ContinuousEsoGain<double>(variant.spec, omega0);
    const VecX<long double> Ll = ContinuousEsoGain<long double>(variant.spec, omega0);
    constexpr long double kTol = 1e-12L;  // equations.md §8: Ackermann gives ≈ 1e-12 relative
    for (int i = 0; i < L.size(); ++i) EXPECT_TRUE(RelNear(L[i], Ll[i], kTol)) << "l" << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, ContinuousDesign, ::testing::ValuesIn(AllVariants()),
                         [](const ::testing::TestParamInfo<Variant>& info) {
                           return info.param.name;
                         });

// Gains of the equations.md §8 closed forms, in gain order (state 0 first).
std::vector<long double> ClosedFormGain(const ObserverSpec& spec, long double w0, long double wd) {
  const int n = StateCount(spec);
  std::vector<long double> l;
  if (spec.kind == ObserverKind::kHeso) {
    const long double w2 = wd * wd;
    l = {5 * w0, 10 * w0 * w0 - w2, 10 * std::pow(w0, 3.0L) - 5 * w0 * w2,
         5 * std::pow(w0, 4.0L) - 10 * w0 * w0 * w2 + w2 * w2, std::pow(w0, 5.0L)};
  } else if (spec.kind == ObserverKind::kNheso) {
    const long double w2 = wd * wd;
    l = {6 * w0,
         15 * w0 * w0 - w2,
         20 * std::pow(w0, 3.0L) - 6 * w0 * w2,
         15 * std::pow(w0, 4.0L) - 15 * w0 * w0 * w2 + w2 * w2,
         6 * std::pow(w0, 5.0L) - 20 * std::pow(w0, 3.0L) * w2 + 6 * w0 * w2 * w2,
         std::pow(w0, 6.0L)};
  } else {
    for (int i = 1; i <= n; ++i) l.push_back(Binomial(n, i) * std::pow(w0, i));
  }
  return l;
}

TEST(ContinuousClosedForm, PolynomialFamilyIsBinomial) {
  // l_i = C(n, i) ω0^i, eq. (21); the N-variants with their extra state.
  for (ObserverKind kind :
       {ObserverKind::kLeso, ObserverKind::kGeso, ObserverKind::kNleso, ObserverKind::kNgeso}) {
    for (int m : {1, 2, 3, 4}) {
      if ((kind == ObserverKind::kLeso || kind == ObserverKind::kNleso) && m != 1) continue;
      const ObserverSpec spec = Spec(kind, m);
      for (double w0 : kOmega0) {
        const VecX<double> L = ContinuousEsoGain<double>(spec, w0);
        const std::vector<long double> want = ClosedFormGain(spec, w0, 0.0L);
        ASSERT_EQ(L.size(), static_cast<long>(want.size()));
        for (int i = 0; i < L.size(); ++i)
          EXPECT_TRUE(RelNear(L[i], want[i], 1e-12L))  // equations.md §8: 1e-12 relative
              << ObserverName(kind) << " m=" << m << " ω0=" << w0 << " l" << i;
      }
    }
  }
  // Spot values of equations.md §8 (LESO 3ω0, 3ω0², ω0³; GESO 5ω0 … ω0⁵) at ω0 = 10.
  const VecX<double> leso = ContinuousEsoGain<double>(Spec(ObserverKind::kLeso), 10.0);
  EXPECT_TRUE(RelNear(leso[0], 30.0, 1e-12L));
  EXPECT_TRUE(RelNear(leso[1], 300.0, 1e-12L));
  EXPECT_TRUE(RelNear(leso[2], 1000.0, 1e-12L));
  const VecX<double> geso = ContinuousEsoGain<double>(Spec(ObserverKind::kGeso, 3), 10.0);
  const double geso_want[5] = {50.0, 1000.0, 10000.0, 50000.0, 100000.0};
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(RelNear(geso[i], geso_want[i], 1e-12L)) << "l" << i;
}

TEST(ContinuousClosedForm, HarmonicVariantsMatchSpecFormulas) {
  for (ObserverKind kind : {ObserverKind::kHeso, ObserverKind::kNheso}) {
    for (double w0 : kOmega0) {
      for (double wd : {0.5, 1.0, 3.0}) {
        const ObserverSpec spec = Spec(kind, 3, {wd});
        const VecX<double> L = ContinuousEsoGain<double>(spec, w0);
        const std::vector<long double> want = ClosedFormGain(spec, w0, wd);
        ASSERT_EQ(L.size(), static_cast<long>(want.size()));
        for (int i = 0; i < L.size(); ++i) {
          // Relative to the largest term of the closed form (ω0^{i+1}·C),
          // not to the gain: l4 = 5ω0⁴ − 10ω0²ωd² + ωd⁴ may nearly cancel.
          const long double scale =
              std::max(std::fabs(want[i]), Binomial(L.size(), i + 1) * std::pow(w0, i + 1.0));
          EXPECT_TRUE(RelNear(L[i], want[i], 1e-12L, scale))
              << ObserverName(kind) << " ω0=" << w0 << " ωd=" << wd << " l" << i;
        }
      }
    }
  }
}

TEST(ContinuousClosedForm, BinomialGainsDoNotPlaceHesoPoles) {
  // Negative control for the polynomial check, and equations.md §19's fix: eq. (21)'s
  // binomial gains l_i = C(5, i) ω0^i ignore the −ωd² term of HESO, so
  // det(sI − (A − LC)) is not (s + ω0)⁵. The difference in the s¹ and s⁰
  // coefficients is ωd²·(10ω0³ … ) — relative O(ωd²/ω0²) = 1e-2 at ω0 = 10.
  const ObserverSpec spec = Spec(ObserverKind::kHeso, 3, {1.0});
  const EsoModel<double> m = ContinuousEsoModel<double>(spec);
  MatX<long double> closed = m.A.cast<long double>();
  for (int i = 0; i < 5; ++i) closed(i, 0) -= Binomial(5, i + 1) * std::pow(10.0L, i + 1.0L);
  const std::vector<long double> got = CharPoly(closed);
  const std::vector<long double> want = RepeatedRootPoly(5, -10.0L);
  long double worst = 0;
  for (int k = 0; k <= 5; ++k) worst = std::max(worst, std::fabs(got[k] / want[k] - 1.0L));
  EXPECT_GT(worst, 1e-3L) << "the check would not see a wrong HESO gain";
}

// ---------------------------------------------------------------------------
// Discrete design.

// One discrete design point: every (ω0, Ts, form) of the grid is run inside
// each test (SCOPED_TRACE names it), so that a variant is one test case.
struct DesignPoint {
  double omega0, Ts;
  ObserverForm form;
  DiscreteEso<double> d;
  int n;
  long double beta;  // e^{−ω0 Ts}
  std::string Name() const {
    return "ω0=" + NameNum(omega0) + " Ts=" + NameNum(Ts) +
           (form == ObserverForm::kCurrent ? " current" : " predictive");
  }
};

template <typename F>
void ForEachDesign(const ObserverSpec& spec, const F& f) {
  for (double w0 : kOmega0)
    for (double Ts : kTs)
      for (ObserverForm form : {ObserverForm::kCurrent, ObserverForm::kPredictive}) {
        DesignPoint p{w0,   Ts,
                      form, DesignDiscreteEso<double>(spec, w0, Ts, form),
                      0,    std::exp(-static_cast<long double>(w0) * Ts)};
        p.n = static_cast<int>(p.d.Ad.rows());
        SCOPED_TRACE(p.Name());
        f(p);
      }
}

class DiscreteDesign : public ::testing::TestWithParam<Variant> {};

TEST_P(DiscreteDesign, CharacteristicPolynomialIsRepeatedBeta) {
  const ObserverSpec& spec = GetParam().spec;
  long double worst = 0;
  ForEachDesign(spec, [&](const DesignPoint& p) {
    ASSERT_EQ(p.n, StateCount(spec));
    const std::vector<long double> got = CharPoly(ErrorDynamics(p.d).cast<long double>());
    const std::vector<long double> want = RepeatedRootPoly(p.n, p.beta);
    // Norm-wise relative: the scale is ‖want‖₁ = (1 + β)ⁿ. The coefficients
    // C(n,k)(−β)^{n−k} range from O(10) down to βⁿ (6e-6 for n = 8,
    // β = 0.22), and the small ones are sums of O(1) products of entries that
    // each carry ε rounding, so their error is absolute (measured ≤ 7e-13 of
    // the scale), not relative. 1e-9 of (1 + β)ⁿ still fails for any gain
    // off by ≈ 1e-9: a gain error δL moves the coefficients by ≈ ‖δL‖ times
    // O(1) (powers of Ts folded in).
    constexpr long double kTol = 1e-9L;
    const long double scale = std::pow(1.0L + p.beta, static_cast<long double>(p.n));
    for (int k = 0; k <= p.n; ++k) {
      EXPECT_TRUE(RelNear(got[k], want[k], kTol, scale)) << "coefficient of z^" << k;
      worst = std::max(worst, std::fabs(got[k] - want[k]) / scale);
    }
  });
  RecordProperty("worst_coefficient_error", testing::Sci(static_cast<double>(worst)));
}

TEST_P(DiscreteDesign, EigenvaluesWithinRepeatedRootScatter) {
  // An n-fold eigenvalue of a nonderogatory matrix moves by ≈ δ^{1/n} under
  // a perturbation δ; a backward-stable eigensolver makes δ ≈ ε ‖M‖. The
  // tolerance is 10 (ε ‖M‖)^{1/n}: ≈ 6e-5 for n = 3, ≈ 1e-2 for n = 8 (the
  // worst measured scatter is a third of it).
  double worst = 0;
  ForEachDesign(GetParam().spec, [&](const DesignPoint& p) {
    const MatX<double> M = ErrorDynamics(p.d);
    Eigen::EigenSolver<MatX<double>> es(M, false);
    ASSERT_EQ(es.info(), Eigen::Success);
    const double eps = std::numeric_limits<double>::epsilon();
    const double tol = 10.0 * std::pow(eps * M.norm(), 1.0 / p.n);
    const std::complex<double> beta(static_cast<double>(p.beta), 0.0);
    for (int i = 0; i < p.n; ++i) {
      const std::complex<double> lam = es.eigenvalues()[i];
      worst = std::max(worst, std::abs(lam - beta) / tol);
      EXPECT_LT(std::abs(lam - beta), tol) << "λ" << i << " = " << lam << ", β = " << beta;
    }
  });
  RecordProperty("scatter_over_tolerance", testing::Sci(worst));
}

TEST_P(DiscreteDesign, GainAgreesWithLongDoubleDesign) {
  const ObserverSpec& spec = GetParam().spec;
  double worst = 0;
  ForEachDesign(spec, [&](const DesignPoint& p) {
    const DiscreteEso<long double> dl =
        DesignDiscreteEso<long double>(spec, p.omega0, p.Ts, p.form);
    // equations.md §8: test L against an independent computation to 1e-9 relative
    // (measured ≤ 8e-14).
    constexpr long double kTol = 1e-9L;
    for (int i = 0; i < p.n; ++i) {
      EXPECT_TRUE(RelNear(p.d.L[i], dl.L[i], kTol)) << "l" << i;
      worst = std::max<double>(worst, std::fabs((p.d.L[i] - dl.L[i]) / dl.L[i]));
    }
    // A_d and B_d too (entries Ts^k/k! etc.; exact zeros stay exact): the
    // Padé exponential is accurate to a few ulp of each entry.
    for (int i = 0; i < p.n; ++i) {
      EXPECT_TRUE(RelNear(p.d.Bd[i], dl.Bd[i], 1e-13L, std::fabs(dl.Bd[i]) + 1e-300L)) << "B" << i;
      for (int j = 0; j < p.n; ++j)
        EXPECT_TRUE(RelNear(p.d.Ad(i, j), dl.Ad(i, j), 1e-13L, std::fabs(dl.Ad(i, j)) + 1e-300L))
            << "A(" << i << "," << j << ")";
    }
  });
  RecordProperty("worst_relative_gain_error", testing::Sci(worst));
}

TEST_P(DiscreteDesign, PredictiveGainIsAdTimesCurrentGain) {
  const ObserverSpec& spec = GetParam().spec;
  ForEachDesign(spec, [&](const DesignPoint& p) {
    if (p.form != ObserverForm::kPredictive) return;
    const DiscreteEso<long double> cur =
        DesignDiscreteEso<long double>(spec, p.omega0, p.Ts, ObserverForm::kCurrent);
    const VecX<long double> lp = cur.Ad * cur.L;  // L_p = A_d L_c (equations.md §8)
    constexpr long double kTol = 1e-9L;           // same budget as the gain itself
    for (int i = 0; i < p.n; ++i) EXPECT_TRUE(RelNear(p.d.L[i], lp[i], kTol)) << "l" << i;
  });
}

INSTANTIATE_TEST_SUITE_P(AllVariants, DiscreteDesign, ::testing::ValuesIn(AllVariants()),
                         [](const ::testing::TestParamInfo<Variant>& info) {
                           return info.param.name;
                         });

TEST(DiscreteModel, LesoMatchesHandDerivedZoh) {
  // ż = [[0,1,0],[0,0,1],[0,0,0]] z + [0, b0, 0] U: A is nilpotent, so
  // e^{ATs} = I + A Ts + A² Ts²/2 and ∫₀^Ts e^{As} ds B = [Ts²/2, Ts, 0] b0.
  for (double Ts : kTs) {
    for (double b0 : {1.0, 2.5}) {
      ObserverSpec spec = Spec(ObserverKind::kLeso);
      spec.b0 = b0;
      const DiscreteEso<double> d =
          DesignDiscreteEso<double>(spec, 10.0, Ts, ObserverForm::kCurrent);
      Eigen::Matrix3d Ad;
      Ad << 1, Ts, Ts * Ts / 2, 0, 1, Ts, 0, 0, 1;
      const Eigen::Vector3d Bd(Ts * Ts / 2 * b0, Ts * b0, 0.0);
      for (int i = 0; i < 3; ++i) {
        // Padé exponential of a nilpotent matrix: exact up to a few ulp.
        EXPECT_TRUE(RelNear(d.Bd[i], Bd[i], 1e-14L, std::abs(Bd[i]) + 1e-300)) << "B" << i;
        for (int j = 0; j < 3; ++j)
          EXPECT_TRUE(RelNear(d.Ad(i, j), Ad(i, j), 1e-14L, std::abs(Ad(i, j)) + 1e-300))
              << "Ts=" << Ts << " A(" << i << "," << j << ")";
      }
    }
  }
}

TEST(DiscreteModel, HesoMatchesHandDerivedExponential) {
  // HESO [p, v, f, ḟ, w] with f̈ = −ωd² f + w: the (f, ḟ) block of e^{ATs} is
  // the rotation [[c, s/ωd], [−ωd s, c]] (c = cos ωd Ts, s = sin ωd Ts), and
  // f(Ts) picks up w (1 − c)/ωd² from w.
  const double wd = 1.7, Ts = 0.05;
  const DiscreteEso<double> d = DesignDiscreteEso<double>(Spec(ObserverKind::kHeso, 3, {wd}), 10.0,
                                                          Ts, ObserverForm::kCurrent);
  const double c = std::cos(wd * Ts), s = std::sin(wd * Ts);
  EXPECT_TRUE(RelNear(d.Ad(2, 2), c, 1e-14L));
  EXPECT_TRUE(RelNear(d.Ad(2, 3), s / wd, 1e-14L));
  EXPECT_TRUE(RelNear(d.Ad(3, 2), -wd * s, 1e-14L));
  EXPECT_TRUE(RelNear(d.Ad(3, 3), c, 1e-14L));
  EXPECT_TRUE(RelNear(d.Ad(2, 4), (1 - c) / (wd * wd), 1e-12L));
  EXPECT_TRUE(RelNear(d.Ad(3, 4), s / wd, 1e-14L));
  // p(Ts) from f: ∫∫ of f(t) = cos ωd t ⇒ (1 − c)/ωd².
  EXPECT_TRUE(RelNear(d.Ad(0, 2), (1 - c) / (wd * wd), 1e-12L));
  EXPECT_EQ(d.Ad(4, 4), 1.0);
}

}  // namespace
}  // namespace usvtune
