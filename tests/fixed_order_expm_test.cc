// The fixed-order kernels of the discrete observer design
// (core/estimation/fixed_order_expm.h):
//   where Eigen's double packet is 2 wide (generic x86-64, SSE2), every
//   kernel gives Eigen's own result bit for bit, on dense and sparse random
//   matrices of every size the design meets (up to 2 kMaxObserverStates),
//   and DesignDiscreteEso gives what the design written with Eigen's
//   operators gives: the generic build's numbers did not change. With wider
//   packets (USVTUNE_NATIVE) those comparisons are skipped, since Eigen's
//   order is then another one; tools/compare_native.sh compares that build's
//   outputs with a generic build's;
//   in every build, e^M against closed forms and the solves by their
//   residual, with tolerances from the rounding analysis stated at each.
#include "core/estimation/fixed_order_expm.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "core/estimation/eso_design.h"

namespace usvtune {
namespace {

using M = Eigen::MatrixXd;
using V = Eigen::VectorXd;
using R = Eigen::Matrix<double, 1, Eigen::Dynamic>;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxSize = 2 * kMaxObserverStates;  // the ZOH exponential's [[A Ts, I], [0, 0]]

bool EigenPacketIsSse2() { return Eigen::internal::packet_traits<double>::size == 2; }

// Entries whose bits differ (so −0 against +0 counts), and the first of them.
template <typename A>
int BitDifferences(const A& expected, const A& actual, std::string* first) {
  if (expected.rows() != actual.rows() || expected.cols() != actual.cols()) {
    *first = "sizes differ";
    return 1;
  }
  int count = 0;
  for (Eigen::Index j = 0; j < expected.cols(); ++j)
    for (Eigen::Index i = 0; i < expected.rows(); ++i) {
      const double e = expected(i, j), a = actual(i, j);
      if (std::memcmp(&e, &a, sizeof e) == 0) continue;
      if (count++ == 0) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "(%d, %d): Eigen %.17g, fixed order %.17g",
                      static_cast<int>(i), static_cast<int>(j), e, a);
        *first = buf;
      }
    }
  return count;
}

#define EXPECT_SAME_BITS(expected, actual, what)                                   \
  do {                                                                             \
    std::string first_;                                                            \
    const int n_ = BitDifferences(expected, actual, &first_);                      \
    EXPECT_EQ(n_, 0) << what << ": " << n_ << " entries differ, first " << first_; \
  } while (false)

// Dense normal entries, or a quarter of them exactly zero (the design's
// matrices are sparse, and zeros are where the sign of a zero shows).
class RandomMatrices {
 public:
  explicit RandomMatrices(std::uint64_t seed) : rng_(seed) {}
  M Get(int rows, int cols, bool sparse) {
    return M::NullaryExpr(rows, cols,
                          [&] { return sparse && pick_(rng_) == 0 ? 0.0 : normal_(rng_); });
  }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::uniform_int_distribution<int> pick_{0, 3};
};

TEST(FixedOrderAgainstEigen, ProductsAndGemv) {
  if (!EigenPacketIsSse2()) GTEST_SKIP() << "Eigen's packet is not 2 doubles: its order is another";
  RandomMatrices rnd(11);
  for (int trial = 0; trial < 4; ++trial) {
    const bool sparse = trial % 2 == 1;
    for (int m = 2; m <= kMaxSize; ++m)
      for (int k = 1; k <= kMaxSize; ++k)
        for (int n = 2; n <= kMaxSize; n += 3) {
          const M a = rnd.Get(m, k, sparse), b = rnd.Get(k, n, sparse);
          const std::string at =
              " " + std::to_string(m) + "x" + std::to_string(k) + "x" + std::to_string(n);
          EXPECT_SAME_BITS(M(a * b), fixed_order::Product<double>(a, b), "A B" + at);
          EXPECT_SAME_BITS(M((a * 0.01) * b), fixed_order::ScaledProduct<double>(a, 0.01, b),
                           "(A s) B" + at);
        }
    for (int n = 2; n <= kMaxSize; ++n) {
      const M a = rnd.Get(n, n, sparse);
      const V x = rnd.Get(n, 1, sparse);
      const R r = rnd.Get(1, n, sparse);
      const std::string at = " n = " + std::to_string(n);
      EXPECT_SAME_BITS(V(a * x), fixed_order::MatVec<double>(a, x), "M x" + at);
      EXPECT_SAME_BITS(V(0.37 * (a * x)), fixed_order::MatVec<double>(a, x, 0.37), "s (M x)" + at);
      EXPECT_SAME_BITS(R(r * a), fixed_order::RowVecMat<double>(r, a), "r M" + at);
    }
  }
}

TEST(FixedOrderAgainstEigen, Solves) {
  if (!EigenPacketIsSse2()) GTEST_SKIP() << "Eigen's packet is not 2 doubles: its order is another";
  RandomMatrices rnd(12);
  for (int trial = 0; trial < 6; ++trial) {
    const bool sparse = trial % 2 == 1;
    for (int n = 1; n <= kMaxSize; ++n) {
      const M a = rnd.Get(n, n, sparse) + (sparse ? M(M::Identity(n, n)) : M::Zero(n, n));
      const M rhs = rnd.Get(n, 1 + (trial * 7 + n) % kMaxSize, sparse);
      const V b = rnd.Get(n, 1, sparse);
      const std::string at = " n = " + std::to_string(n);
      EXPECT_SAME_BITS(M(a.partialPivLu().solve(rhs)), fixed_order::PartialPivSolve<double>(a, rhs),
                       "partial-pivoting LU, matrix right-hand side" + at);
      EXPECT_SAME_BITS(V(a.partialPivLu().solve(b)), fixed_order::PartialPivSolve<double>(a, b),
                       "partial-pivoting LU, vector" + at);
      EXPECT_SAME_BITS(V(a.fullPivLu().solve(b)), fixed_order::FullPivSolve<double>(a, b),
                       "complete-pivoting LU" + at);
      if (n >= 3) {  // rank n − 1: the unknown behind the zero pivot is set to 0
        M singular = a;
        singular.col(n - 1) = 2.0 * singular.col(0);
        EXPECT_SAME_BITS(V(singular.fullPivLu().solve(b)),
                         fixed_order::FullPivSolve<double>(singular, b),
                         "complete-pivoting LU, rank n - 1" + at);
      }
    }
  }
}

// ‖M‖₁ from 0.003 to 60 passes every branch: Padé 3, 5, 7, 9 and 13 with
// 0 to 4 squarings.
TEST(FixedOrderAgainstEigen, MatrixExponential) {
  if (!EigenPacketIsSse2()) GTEST_SKIP() << "Eigen's packet is not 2 doubles: its order is another";
  RandomMatrices rnd(13);
  for (int trial = 0; trial < 4; ++trial)
    for (int n = 1; n <= kMaxSize; ++n)
      for (double target : {0.003, 0.1, 0.5, 1.5, 4.0, 60.0}) {
        M a = rnd.Get(n, n, trial % 2 == 1);
        const double norm1 = a.cwiseAbs().colwise().sum().maxCoeff();
        if (norm1 > 0.0) a *= target / norm1;
        EXPECT_SAME_BITS(M(a.exp()), fixed_order::MatrixExp(a),
                         "e^M, n = " + std::to_string(n) + ", |M|_1 = " + std::to_string(target));
      }
}

// The design as it was written with Eigen's operators (before
// fixed_order_expm.h): in a generic build the fixed-order one must give its
// bits, for every variant, both forms, and sizes up to kMaxObserverStates.
DiscreteEso<double> EigenOperatorDesign(const ObserverSpec& spec, double omega0, double Ts,
                                        ObserverForm form) {
  const EsoModel<double> m = ContinuousEsoModel<double>(spec);
  const int n = static_cast<int>(m.A.rows());
  DiscreteEso<double> d;
  d.form = form;
  M aug = M::Zero(2 * n, 2 * n);
  aug.topLeftCorner(n, n) = m.A * Ts;
  aug.topRightCorner(n, n) = M::Identity(n, n);
  const M phi1 = M(aug.exp()).topRightCorner(n, n);
  const M delta = (m.A * Ts) * phi1;
  d.Ad = M::Identity(n, n) + delta;
  d.Bd = Ts * (phi1 * m.B);
  R row = OutputRow<double>(n);
  M O(n, n);
  for (int i = 0; i < n; ++i) {
    O.row(i) = row;
    row = row * delta;
  }
  V col_scale(n);
  for (int j = 0; j < n; ++j) {
    const double c = O.col(j).cwiseAbs().maxCoeff();
    col_scale[j] = c > 0.0 ? c : 1.0;
    O.col(j) /= col_scale[j];
  }
  V en = V::Zero(n);
  en[n - 1] = 1.0;
  V q = O.fullPivLu().solve(en).cwiseQuotient(col_scale);
  if (form == ObserverForm::kCurrent) q = d.Ad.partialPivLu().solve(q);
  const M shifted = delta + (-std::expm1(-omega0 * Ts)) * M::Identity(n, n);
  d.L = q;
  for (int i = 0; i < n; ++i) d.L = shifted * d.L;
  return d;
}

TEST(FixedOrderAgainstEigen, DiscreteDesign) {
  if (!EigenPacketIsSse2()) GTEST_SKIP() << "Eigen's packet is not 2 doubles: its order is another";
  const ObserverKind kinds[] = {ObserverKind::kLeso,  ObserverKind::kGeso,  ObserverKind::kHeso,
                                ObserverKind::kNleso, ObserverKind::kNgeso, ObserverKind::kNheso};
  for (ObserverKind kind : kinds)
    for (int order = 1; order <= 8; ++order) {
      ObserverSpec spec;
      spec.kind = kind;
      spec.geso_order = order;
      spec.omegad.clear();
      for (int i = 0; i < order; ++i) spec.omegad.push_back(0.6 + 1.1 * i);
      if (!spec.IsValid(nullptr)) continue;
      if (!IsPolynomialVariant(kind) && !IsHarmonicVariant(kind) && order > 1) continue;
      for (ObserverForm form : {ObserverForm::kCurrent, ObserverForm::kPredictive})
        for (double omega0 : {3.0, 10.0, 40.0})
          for (double Ts : {0.001, 0.01, 0.05, 1.5}) {
            const DiscreteEso<double> e = EigenOperatorDesign(spec, omega0, Ts, form);
            const DiscreteEso<double> f = DesignDiscreteEso<double>(spec, omega0, Ts, form);
            const std::string at = std::string(ObserverName(kind)) + " order " +
                                   std::to_string(order) + " omega0 " + std::to_string(omega0) +
                                   " Ts " + std::to_string(Ts);
            EXPECT_SAME_BITS(e.Ad, f.Ad, "A_d, " + at);
            EXPECT_SAME_BITS(e.Bd, f.Bd, "B_d, " + at);
            EXPECT_SAME_BITS(e.L, f.L, "L, " + at);
          }
    }
}

// In every build. A nilpotent chain N (ones on the superdiagonal, times t):
// e^N = Σ N^k / k!, exact in binary where t is a power of 2; the Padé
// approximant of degree ≥ 3 reproduces the series of an n ≤ 4 chain up to
// rounding, each entry a sum of ≤ 13 terms: 16 ε relative.
TEST(FixedOrderExp, NilpotentChainClosedForm) {
  for (int n = 2; n <= 4; ++n)
    for (double t : {0.25, 1.0, 4.0}) {
      M N = M::Zero(n, n);
      for (int i = 0; i + 1 < n; ++i) N(i, i + 1) = t;
      const M e = fixed_order::MatrixExp(N);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int k = j - i;
          const double expected = k < 0 ? 0.0 : std::pow(t, k) / std::tgamma(k + 1.0);
          EXPECT_NEAR(e(i, j), expected, 16 * kEps * std::max(1.0, expected))
              << "n " << n << " t " << t << " (" << i << ", " << j << ")";
        }
    }
}

// e^{[[0, −θ], [θ, 0]]} is the rotation by θ. The backward error of the
// scaling-and-squaring method is ≤ ε‖M‖ (Higham 2005), so the entries are
// right to about ε θ and s squarings amplify it: 64 ε (1 + θ).
TEST(FixedOrderExp, RotationClosedForm) {
  for (double theta : {1e-3, 0.3, 1.0, 2.5, 7.0, 30.0}) {
    M a(2, 2);
    a << 0.0, -theta, theta, 0.0;
    const M e = fixed_order::MatrixExp(a);
    const double tol = 64 * kEps * (1.0 + theta);
    EXPECT_NEAR(e(0, 0), std::cos(theta), tol) << theta;
    EXPECT_NEAR(e(1, 0), std::sin(theta), tol) << theta;
    EXPECT_NEAR(e(0, 1), -std::sin(theta), tol) << theta;
    EXPECT_NEAR(e(1, 1), std::cos(theta), tol) << theta;
  }
}

// Backward stability of LU with pivoting: the residual ‖M x − b‖∞ of a
// well-conditioned M (diagonally dominant: M = n I + a normal matrix of
// norm ≲ 2√n, so the growth factor stays O(1)) is ≤ c n ε ‖M‖∞ ‖x‖∞; c = 8
// covers the factorization and both triangular solves.
TEST(FixedOrderSolve, ResidualOfWellConditionedSystems) {
  RandomMatrices rnd(14);
  for (int n = 1; n <= kMaxSize; ++n) {
    const M a = rnd.Get(n, n, false) + n * M(M::Identity(n, n));
    const V b = rnd.Get(n, 1, false);
    const M rhs = rnd.Get(n, 3, false);
    const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
    const V xp = fixed_order::PartialPivSolve<double>(a, b);
    const V xf = fixed_order::FullPivSolve<double>(a, b);
    const M xm = fixed_order::PartialPivSolve<double>(a, rhs);
    EXPECT_LE((a * xp - b).cwiseAbs().maxCoeff(), 8 * n * kEps * norm * xp.cwiseAbs().maxCoeff())
        << n;
    EXPECT_LE((a * xf - b).cwiseAbs().maxCoeff(), 8 * n * kEps * norm * xf.cwiseAbs().maxCoeff())
        << n;
    EXPECT_LE((a * xm - rhs).cwiseAbs().maxCoeff(), 8 * n * kEps * norm * xm.cwiseAbs().maxCoeff())
        << n;
  }
}

}  // namespace
}  // namespace usvtune
