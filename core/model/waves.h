// Wave force as a seeded sum of sinusoids drawn from a JONSWAP spectrum
// (equations.md §3, JONSWAP waves): the disturbance that is not a single sinusoid.
//
//   S(ω) = α ω⁻⁵ exp(−1.25 (ω_p/ω)⁴) γ^{exp(−(ω−ω_p)²/(2σ²ω_p²))}
//   ζ(t) = Σ_j √(2 S(ω_j) Δω) cos(ω_j t + φ_j)
//   τ_wave = ζ(t) [K_x cos β_r, K_y sin β_r, K_n sin 2β_r],  β_r = β_wave − ψ
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace usvtune {

struct WaveOptions {
  double hs_m = 0.05;                        // significant wave height H_s [m]
  double tp_s = 1.5;                         // peak period T_p [s]
  double gamma = 3.3;                        // JONSWAP peak enhancement γ [-]
  double direction_rad = 0.0;                // β_wave, earth-frame direction of travel
  Eigen::Vector3d gain{240.0, 240.0, 24.0};  // K = [K_x, K_y, K_n] [N/m, N/m, N]
  int components = 50;                       // N sinusoids, one per equal bin of [0.5, 3] ω_p
  std::uint64_t seed = 1;
};

// JONSWAP spectral density with α = 1 (equations.md §3); multiply by α.
double JonswapShape(double omega, double omega_p, double gamma);

// The sampled wave train: frequencies, amplitudes and phases fixed at
// construction from the seed, so evaluation is allocation-free.
class WaveTrain {
 public:
  explicit WaveTrain(const WaveOptions& options);

  double Elevation(double t) const;
  Eigen::Vector3d Force(double t, double psi) const;
  // Same, with the heading given as cos ψ, sin ψ.
  Eigen::Vector3d Force(double t, double cos_psi, double sin_psi) const {
    return ForceFromElevation(Elevation(t), cos_psi, sin_psi);
  }
  // The force of elevation ζ at heading ψ: the only state-dependent factor,
  // so a tabulated ζ(t) (core/model/disturbance_table.h) gives the same force.
  Eigen::Vector3d ForceFromElevation(double zeta, double cos_psi, double sin_psi) const {
    const double gain[3] = {options_.gain[0], options_.gain[1], options_.gain[2]};
    double f[3];
    ForceOfElevation(zeta, cos_psi, sin_psi, cos_dir_, sin_dir_, gain, f);
    return {f[0], f[1], f[2]};
  }
  // Its products on T = double or a batch's Lanes<K> (core/sim/lanes.h), with
  // this train's cos β_wave, sin β_wave and gain K given: one formula for the
  // scalar plant and the lanes, so that a lane gives the scalar bits.
  template <typename T>
  static void ForceOfElevation(const T& zeta, const T& cos_psi, const T& sin_psi, const T& cos_dir,
                               const T& sin_dir, const T (&gain)[3], T force[3]) {
    // β_r = β_wave − ψ
    const T c_r = cos_dir * cos_psi + sin_dir * sin_psi;
    const T s_r = sin_dir * cos_psi - cos_dir * sin_psi;
    force[0] = zeta * gain[0] * c_r;
    force[1] = zeta * gain[1] * s_r;
    force[2] = zeta * gain[2] * (2.0 * s_r * c_r);
  }
  double cos_dir() const { return cos_dir_; }
  double sin_dir() const { return sin_dir_; }
  const WaveOptions& options() const { return options_; }

  const std::vector<double>& omegas() const { return omega_; }
  const std::vector<double>& amplitudes() const { return amplitude_; }
  double alpha() const { return alpha_; }

 private:
  WaveOptions options_;
  double alpha_ = 0.0;
  double cos_dir_ = 1.0, sin_dir_ = 0.0;  // of β_wave
  std::vector<double> omega_, amplitude_, phase_;
};

}  // namespace usvtune
