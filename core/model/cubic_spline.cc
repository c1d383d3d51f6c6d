#include "core/model/cubic_spline.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace usvtune {

CubicSpline3::CubicSpline3(std::vector<double> t, std::vector<Eigen::Vector3d> y)
    : t_(std::move(t)), y_(std::move(y)) {
  const std::size_t n = t_.size();
  if (n != y_.size())
    throw std::invalid_argument("CubicSpline3: " + std::to_string(n) + " times but " +
                                std::to_string(y_.size()) + " values");
  if (n < 4)
    throw std::invalid_argument("CubicSpline3: " + std::to_string(n) +
                                " points; a not-a-knot cubic spline needs at least 4");
  for (std::size_t i = 1; i < n; ++i)
    if (!(t_[i] > t_[i - 1]))
      throw std::invalid_argument("CubicSpline3: t must be strictly increasing (point " +
                                  std::to_string(i) + ")");

  // Continuity of S' gives, for i = 1 … n−2,
  //   h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1}
  //     = 6 [(y_{i+1} − y_i)/h_i − (y_i − y_{i−1})/h_{i−1}];
  // not-a-knot eliminates M_0 and M_{n−1} from the first and last rows. The
  // reduced system stays strictly diagonally dominant for any spacing, so
  // the Thomas algorithm needs no pivoting.
  const std::size_t N = n - 2;
  std::vector<double> h(n - 1), a(N), b(N), c(N);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = t_[i + 1] - t_[i];
  std::vector<Eigen::Vector3d> d(N);
  for (std::size_t j = 0; j < N; ++j) {
    const std::size_t i = j + 1;
    a[j] = h[i - 1];
    b[j] = 2.0 * (h[i - 1] + h[i]);
    c[j] = h[i];
    d[j] = 6.0 * ((y_[i + 1] - y_[i]) / h[i] - (y_[i] - y_[i - 1]) / h[i - 1]);
  }
  // M_0 = ((h0 + h1) M_1 − h0 M_2) / h1.
  b[0] += h[0] * (h[0] + h[1]) / h[1];
  c[0] -= h[0] * h[0] / h[1];
  a[0] = 0.0;
  // M_{n−1} = ((h_{n−3} + h_{n−2}) M_{n−2} − h_{n−2} M_{n−3}) / h_{n−3}.
  const double hl = h[n - 2], hp = h[n - 3];
  b[N - 1] += hl * (hp + hl) / hp;
  a[N - 1] -= hl * hl / hp;
  c[N - 1] = 0.0;

  for (std::size_t j = 1; j < N; ++j) {
    const double w = a[j] / b[j - 1];
    b[j] -= w * c[j - 1];
    d[j] -= w * d[j - 1];
  }
  m_.assign(n, Eigen::Vector3d::Zero());
  m_[N] = d[N - 1] / b[N - 1];
  for (std::size_t j = N - 1; j-- > 0;) m_[j + 1] = (d[j] - c[j] * m_[j + 2]) / b[j];
  m_[0] = ((h[0] + h[1]) * m_[1] - h[0] * m_[2]) / h[1];
  m_[n - 1] = ((hp + hl) * m_[n - 2] - hl * m_[n - 3]) / hp;
}

void CubicSpline3::Evaluate(double t, Eigen::Vector3d* y, Eigen::Vector3d* dy,
                            Eigen::Vector3d* ddy) const {
  const std::size_t n = t_.size();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i =
      std::min<std::size_t>(n - 2, it == t_.begin() ? 0 : std::size_t(it - t_.begin()) - 1);
  const double h = t_[i + 1] - t_[i];
  const double A = t_[i + 1] - t, B = t - t_[i];
  const Eigen::Vector3d& M0 = m_[i];
  const Eigen::Vector3d& M1 = m_[i + 1];
  *y = (M0 * (A * A * A) + M1 * (B * B * B)) / (6.0 * h) + (y_[i] / h - M0 * (h / 6.0)) * A +
       (y_[i + 1] / h - M1 * (h / 6.0)) * B;
  *dy = (M1 * (B * B) - M0 * (A * A)) / (2.0 * h) + (y_[i + 1] - y_[i]) / h - (M1 - M0) * (h / 6.0);
  *ddy = (M0 * A + M1 * B) / h;
}

}  // namespace usvtune
