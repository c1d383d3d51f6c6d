// The manifold of the log input gain block (input_gain.h, equations.md
// §13.8): log g stays in the span of the free directions A (3 × m, m < 3),
// Plus(x, δ) = x + A δ, so that one gain parameter can scale several DOFs
// together (a thrust gain: A = [1 1 1]ᵀ) and the others stay at g = 1. The
// block starts at log g = 0, which is in the span, so every point is.
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/QR>

namespace usvtune {

class InputGainManifold final : public ceres::Manifold {
 public:
  explicit InputGainManifold(const Eigen::Matrix<double, 3, Eigen::Dynamic>& directions)
      : a_(directions), pinv_(directions.completeOrthogonalDecomposition().pseudoInverse()) {}

  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return static_cast<int>(a_.cols()); }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::VectorXd> d(delta, a_.cols());
    Eigen::Map<Eigen::Vector3d> out(x_plus_delta);
    out = Eigen::Map<const Eigen::Vector3d>(x) + a_ * d;
    return true;
  }
  // Row-major 3 × m: A.
  bool PlusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> j(
        jacobian, 3, a_.cols());
    j = a_;
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    Eigen::Map<Eigen::VectorXd> out(y_minus_x, a_.cols());
    out = pinv_ * (Eigen::Map<const Eigen::Vector3d>(y) - Eigen::Map<const Eigen::Vector3d>(x));
    return true;
  }
  // Row-major m × 3: A⁺.
  bool MinusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> j(
        jacobian, a_.cols(), 3);
    j = pinv_;
    return true;
  }

 private:
  Eigen::Matrix<double, 3, Eigen::Dynamic> a_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> pinv_;
};

}  // namespace usvtune
