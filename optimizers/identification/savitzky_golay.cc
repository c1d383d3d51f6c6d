#include "optimizers/identification/savitzky_golay.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace usvtune {

std::vector<double> SavitzkyGolay(const std::vector<double>& y, double dt, int half_window,
                                  int order, int derivative) {
  const int n = static_cast<int>(y.size());
  const int w = 2 * half_window + 1;
  if (half_window < 1 || order < derivative || order >= w || derivative < 0 || derivative > 2)
    throw std::invalid_argument("SavitzkyGolay: half_window " + std::to_string(half_window) +
                                ", order " + std::to_string(order) + ", derivative " +
                                std::to_string(derivative) + " is not a valid filter");
  if (n < w)
    throw std::invalid_argument("SavitzkyGolay: " + std::to_string(n) +
                                " samples are fewer than the window of " + std::to_string(w));
  // Vandermonde matrix in the offset j ∈ [−m, m]; the pseudo-inverse rows
  // give the polynomial coefficients, so the weights for evaluating the
  // d-th derivative at offset j are the d-th derivative of the monomials
  // at j times pinv(V).
  Eigen::MatrixXd V(w, order + 1);
  for (int i = 0; i < w; ++i)
    for (int p = 0; p <= order; ++p) V(i, p) = std::pow(double(i - half_window), p);
  const Eigen::MatrixXd pinv = V.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixXd weights(w, w);  // row = offset at which we evaluate
  for (int j = 0; j < w; ++j) {
    const double x = j - half_window;
    Eigen::RowVectorXd basis = Eigen::RowVectorXd::Zero(order + 1);
    for (int p = derivative; p <= order; ++p) {
      double c = 1.0;
      for (int q = 0; q < derivative; ++q) c *= (p - q);
      basis[p] = c * std::pow(x, p - derivative);
    }
    weights.row(j) = basis * pinv;
  }
  const double scale = std::pow(dt, -derivative);
  std::vector<double> out(n);
  for (int k = 0; k < n; ++k) {
    const int centre = std::clamp(k, half_window, n - 1 - half_window);
    const int row = k - centre + half_window;
    double s = 0.0;
    for (int i = 0; i < w; ++i) s += weights(row, i) * y[centre - half_window + i];
    out[k] = s * scale;
  }
  return out;
}

}  // namespace usvtune
