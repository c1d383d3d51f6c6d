#include "core/model/waves.h"

#include <cmath>
#include <numbers>

#include "core/model/random.h"

namespace usvtune {

double JonswapShape(double omega, double omega_p, double gamma) {
  if (omega <= 0.0) return 0.0;
  const double sigma = omega <= omega_p ? 0.07 : 0.09;
  const double d = omega - omega_p;
  const double peak = std::exp(-d * d / (2.0 * sigma * sigma * omega_p * omega_p));
  const double w4 = std::pow(omega_p / omega, 4);
  return std::pow(omega, -5) * std::exp(-1.25 * w4) * std::pow(gamma, peak);
}

WaveTrain::WaveTrain(const WaveOptions& options)
    : options_(options),
      cos_dir_(std::cos(options.direction_rad)),
      sin_dir_(std::sin(options.direction_rad)) {
  const double omega_p = 2.0 * std::numbers::pi / options.tp_s;

  // α such that 4 √m0 = H_s, m0 = ∫ S dω. The spectrum is negligible
  // outside [0.2, 10] ω_p (ω⁻⁵ tail, exp(−1.25 (ω_p/ω)⁴) head); the
  // trapezoid on 20,000 intervals is converged to ~1e-10 there.
  const double lo = 0.2 * omega_p, hi = 10.0 * omega_p;
  const int n = 20000;
  const double h = (hi - lo) / n;
  double m0 =
      0.5 * (JonswapShape(lo, omega_p, options.gamma) + JonswapShape(hi, omega_p, options.gamma));
  for (int i = 1; i < n; ++i) m0 += JonswapShape(lo + i * h, omega_p, options.gamma);
  m0 *= h;
  alpha_ = (options.hs_m / 4.0) * (options.hs_m / 4.0) / m0;

  // One component per equal bin of [0.5, 3] ω_p, frequency uniform in its
  // bin (no common period) and phase uniform, drawn in that order.
  Rng rng(options.seed);
  const int count = options.components;
  const double bin_lo = 0.5 * omega_p, bin_hi = 3.0 * omega_p;
  const double d_omega = (bin_hi - bin_lo) / count;
  omega_.resize(count);
  amplitude_.resize(count);
  phase_.resize(count);
  for (int j = 0; j < count; ++j) {
    omega_[j] = rng.Uniform(bin_lo + j * d_omega, bin_lo + (j + 1) * d_omega);
    phase_[j] = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const double s = alpha_ * JonswapShape(omega_[j], omega_p, options.gamma);
    amplitude_[j] = std::sqrt(2.0 * s * d_omega);
  }
}

double WaveTrain::Elevation(double t) const {
  double zeta = 0.0;
  for (std::size_t j = 0; j < omega_.size(); ++j)
    zeta += amplitude_[j] * std::cos(omega_[j] * t + phase_[j]);
  return zeta;
}

Eigen::Vector3d WaveTrain::Force(double t, double psi) const {
  return Force(t, std::cos(psi), std::sin(psi));
}

}  // namespace usvtune
