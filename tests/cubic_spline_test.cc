// The tabulated-reference spline (core/model/cubic_spline.h): exact on cubics
// (the not-a-knot property), and the interpolation orders h⁴, h³, h² of
// the value and its two derivatives on a smooth signal, ends included.
#include "core/model/cubic_spline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace usvtune {
namespace {

// Per channel: a cubic, a quadratic, a line.
Eigen::Vector3d Poly(double t) {
  return {0.3 * t * t * t - t * t + 2 * t - 1, 4 * t * t - t, 5 - 2 * t};
}
Eigen::Vector3d PolyD(double t) { return {0.9 * t * t - 2 * t + 2, 8 * t - 1, -2}; }
Eigen::Vector3d PolyDD(double t) { return {1.8 * t - 2, 8, 0}; }

TEST(CubicSpline, ReproducesACubicExactlyOnAnIrregularGrid) {
  std::vector<double> t = {0.0, 0.13, 0.5, 0.61, 1.4, 2.0, 2.05, 3.0};
  std::vector<Eigen::Vector3d> y;
  for (double ti : t) y.push_back(Poly(ti));
  const CubicSpline3 s(t, y);
  for (double tt = 0.0; tt <= 3.0; tt += 0.0137) {
    Eigen::Vector3d v, d, dd;
    s.Evaluate(tt, &v, &d, &dd);
    // Exact in exact arithmetic; the tolerance is rounding on O(10) values
    // through a well-conditioned (diagonally dominant) solve.
    EXPECT_LT((v - Poly(tt)).cwiseAbs().maxCoeff(), 1e-12) << "t = " << tt;
    EXPECT_LT((d - PolyD(tt)).cwiseAbs().maxCoeff(), 1e-11) << "t = " << tt;
    EXPECT_LT((dd - PolyDD(tt)).cwiseAbs().maxCoeff(), 1e-10) << "t = " << tt;
  }
}

TEST(CubicSpline, FourPointsGiveTheCubicThroughThem) {
  const std::vector<double> t = {-1.0, 0.0, 0.5, 2.0};
  std::vector<Eigen::Vector3d> y;
  for (double ti : t) y.push_back(Poly(ti));
  const CubicSpline3 s(t, y);
  Eigen::Vector3d v, d, dd;
  s.Evaluate(1.2, &v, &d, &dd);
  EXPECT_LT((v - Poly(1.2)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((dd - PolyDD(1.2)).cwiseAbs().maxCoeff(), 1e-11);
}

// Max errors of (y, ẏ, ÿ) over [0, 4] for sin(2t) sampled at step h.
std::array<double, 3> SineErrors(double h) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> y;
  const int n = static_cast<int>(std::lround(4.0 / h));
  for (int i = 0; i <= n; ++i) {
    t.push_back(i * h);
    y.push_back(Eigen::Vector3d::Constant(std::sin(2 * i * h)));
  }
  const CubicSpline3 s(t, y);
  std::array<double, 3> e{};
  for (int k = 0; k <= 4000; ++k) {
    const double tt = 4.0 * k / 4000;
    Eigen::Vector3d v, d, dd;
    s.Evaluate(tt, &v, &d, &dd);
    e[0] = std::max(e[0], std::abs(v[0] - std::sin(2 * tt)));
    e[1] = std::max(e[1], std::abs(d[0] - 2 * std::cos(2 * tt)));
    e[2] = std::max(e[2], std::abs(dd[0] + 4 * std::sin(2 * tt)));
  }
  return e;
}

TEST(CubicSpline, ConvergesAsHToTheFourThreeAndTwo) {
  const auto coarse = SineErrors(0.1), fine = SineErrors(0.05);
  // Halving h divides the errors by 2^4, 2^3, 2^2. The band allows the
  // next-order term at these h (ratios measured: ≈16.x, 8.x, 4.x).
  const double expected[3] = {16.0, 8.0, 4.0};
  for (int p = 0; p < 3; ++p) {
    const double ratio = coarse[p] / fine[p];
    EXPECT_GT(ratio, 0.8 * expected[p]) << "derivative " << p << " ratio " << ratio;
    EXPECT_LT(ratio, 1.25 * expected[p]) << "derivative " << p << " ratio " << ratio;
  }
  // Size, not only order: the error of the second derivative is at most
  // C h^2 max|y''''| with C = 1/12 inside and a larger constant in the
  // not-a-knot end intervals; C = 1 bounds both (measured: 0.028 against
  // the bound 0.04).
  EXPECT_LT(fine[2], 0.05 * 0.05 * 16.0);
}

TEST(CubicSpline, RejectsTooFewPointsAndNonIncreasingTime) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  EXPECT_THROW(CubicSpline3({0, 1, 2}, {z, z, z}), std::invalid_argument);
  EXPECT_THROW(CubicSpline3({0, 1, 1, 2}, {z, z, z, z}), std::invalid_argument);
  EXPECT_THROW(CubicSpline3({0, 1, 2, 3}, {z, z, z}), std::invalid_argument);
}

}  // namespace
}  // namespace usvtune
