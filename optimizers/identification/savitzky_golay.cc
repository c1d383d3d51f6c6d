#include "optimizers/identification/savitzky_golay.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace usvtune {
namespace {

void CheckFilter(int half_window, int order, int derivative) {
  const int w = 2 * half_window + 1;
  if (half_window < 1 || order < derivative || order >= w || derivative < 0 || derivative > 2)
    throw std::invalid_argument("SavitzkyGolay: half_window " + std::to_string(half_window) +
                                ", order " + std::to_string(order) + ", derivative " +
                                std::to_string(derivative) + " is not a valid filter");
}

// Vandermonde matrix in the offset j ∈ [−m, m]; the pseudo-inverse rows
// give the polynomial coefficients, so the weights for evaluating the
// d-th derivative at offset j are the d-th derivative of the monomials
// at j times pinv(V). Row = offset at which we evaluate (dt = 1).
Eigen::MatrixXd Weights(int half_window, int order, int derivative) {
  const int w = 2 * half_window + 1;
  Eigen::MatrixXd V(w, order + 1);
  for (int i = 0; i < w; ++i)
    for (int p = 0; p <= order; ++p) V(i, p) = std::pow(double(i - half_window), p);
  const Eigen::MatrixXd pinv = V.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixXd weights(w, w);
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
  return weights;
}

}  // namespace

std::vector<double> SavitzkyGolay(const std::vector<double>& y, double dt, int half_window,
                                  int order, int derivative) {
  const int n = static_cast<int>(y.size());
  const int w = 2 * half_window + 1;
  CheckFilter(half_window, order, derivative);
  if (n < w)
    throw std::invalid_argument("SavitzkyGolay: " + std::to_string(n) +
                                " samples are fewer than the window of " + std::to_string(w));
  const Eigen::MatrixXd weights = Weights(half_window, order, derivative);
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

std::vector<double> SavitzkyGolayCentreWeights(int half_window, int order, int derivative) {
  CheckFilter(half_window, order, derivative);
  const Eigen::MatrixXd weights = Weights(half_window, order, derivative);
  std::vector<double> c(2 * half_window + 1);
  for (int i = 0; i < 2 * half_window + 1; ++i) c[i] = weights(half_window, i);
  return c;
}

double DifferenceNoiseStd(const std::vector<double>& y) {
  if (y.size() < 4) return 0.0;
  std::vector<double> a(y.size() - 3);
  for (std::size_t k = 0; k + 3 < y.size(); ++k)
    a[k] = std::abs(y[k + 3] - 3 * y[k + 2] + 3 * y[k + 1] - y[k]);
  const auto mid = a.begin() + a.size() / 2;
  std::nth_element(a.begin(), mid, a.end());
  return 1.482602218505602 * *mid / std::sqrt(20.0);
}

SavitzkyGolayWindow ChooseSavitzkyGolayWindow(const std::vector<double>& y, double dt, int order,
                                              int derivative, int m_min, int m_max,
                                              double noise_ratio) {
  CheckFilter(m_min, order, derivative);
  const int n = static_cast<int>(y.size());
  if (m_max < m_min || n < 2 * m_max + 1)
    throw std::invalid_argument("ChooseSavitzkyGolayWindow: half windows [" +
                                std::to_string(m_min) + ", " + std::to_string(m_max) +
                                "] do not fit " + std::to_string(n) + " samples");
  SavitzkyGolayWindow out;
  out.noise_std = DifferenceNoiseStd(y);
  const double var_unit = out.noise_std * out.noise_std * std::pow(dt, -2.0 * derivative);
  const double scale = std::pow(dt, -derivative);
  for (int m = m_min;; m = std::max(m + 1, static_cast<int>(std::lround(1.5 * m)))) {
    m = std::min(m, m_max);
    const std::vector<double> c = SavitzkyGolayCentreWeights(m, order, derivative);
    double c2 = 0.0;
    for (double v : c) c2 += v * v;
    // The variance of D_m over the interior samples.
    double sum = 0.0, sum2 = 0.0;
    for (int k = m_max; k < n - m_max; ++k) {
      double s = 0.0;
      for (int j = -m; j <= m; ++j) s += c[j + m] * y[k + j];
      s *= scale;
      sum += s;
      sum2 += s * s;
    }
    const double count = double(n - 2 * m_max);
    const double var = std::max(0.0, sum2 / count - (sum / count) * (sum / count));
    const double noise = var_unit * c2, signal = var - noise;
    out.half_window = m;
    out.noise_ratio =
        signal > 0 ? noise / signal : (noise > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    if (out.noise_ratio <= noise_ratio || m == m_max) break;
  }
  return out;
}

}  // namespace usvtune
