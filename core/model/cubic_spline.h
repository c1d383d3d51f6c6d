// An interpolating cubic spline through (t_i, y_i), y ∈ R³, with its first
// and second derivatives: the tabulated reference of equations.md §5 ("a CSV of
// (t, x_d, y_d, ψ_d) with derivatives from a smooth spline").
//
// Not-a-knot end conditions (the third derivative is continuous at t_1 and
// t_{n−2}), so a cubic polynomial is reproduced exactly, derivatives
// included, and no artificial r̈ = 0 is forced at the ends as the natural
// spline would. The second derivatives M_i solve a tridiagonal system in
// O(n) (Eigen's unsupported SplineFitting solves a dense n × n system: 222 s
// for 10,001 rows, measured). Evaluation is a binary search plus a few
// flops, with no allocation.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace usvtune {

class CubicSpline3 {
 public:
  // t strictly increasing, t.size() == y.size() ≥ 4. Throws
  // std::invalid_argument otherwise.
  CubicSpline3(std::vector<double> t, std::vector<Eigen::Vector3d> y);

  // y(t), ẏ(t), ÿ(t). Outside [t_front, t_back] the end cubic is
  // extrapolated (callers check coverage; Scenario::IsValid does).
  void Evaluate(double t, Eigen::Vector3d* y, Eigen::Vector3d* dy, Eigen::Vector3d* ddy) const;

  double t_front() const { return t_.front(); }
  double t_back() const { return t_.back(); }
  std::size_t size() const { return t_.size(); }

 private:
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> y_, m_;  // values and second derivatives at the knots
};

}  // namespace usvtune
