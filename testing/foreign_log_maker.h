// A log made outside usvtune's simulator (issue 16): the Fossen 3-DOF
// model written out and integrated by its own RK4 at 100 substeps per
// sample, a PRBS in τ_x and τ_n with τ_y = 0, and the sensor
// noise from its own generator. Used by tests/identification_foreign_log_test.cc
// and benchmarks/identify_benchmark.cc; nothing here calls core/sim or
// core/model's integrators, so the identifier is checked against an
// independent integration.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "core/model/vessel_model.h"
#include "optimizers/identification/identification_data.h"

namespace usvtune::testing {

// A directionally stable hull without quadratic damping: the Munk moment
// (m22 − m11) u v with the steady v = −m11 u r / Yv takes
// (m22 − m11) m11 u² / Yv ≈ 3.4 N m s from Nr = 6 at u = 1 m/s, leaving it
// positive. Time constants m/D: 12.9 s, 0.56 s, 1.0 s (≥ 5 samples at 10 Hz).
inline HullParams ForeignTruth() { return {25.8, 33.8, 6.0, 2.0, 60.0, 6.0, 0.0, 0.0, 0.0}; }

struct Xorshift {  // the test's own generator, so that no project code makes the log
  std::uint64_t s = 88172645463325252ull;
  double Uniform() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return double(s >> 11) * 0x1.0p-53;
  }
  double Normal() {  // Box–Muller
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
};

using State = std::array<double, 6>;  // x, y, ψ, u, v, r

// M ν̇ + C(ν) ν + D(ν) ν = τ written out (Fossen 2011, diagonal M and D).
inline State Derivative(const HullParams& h, const State& s, const std::array<double, 3>& tau) {
  const double psi = s[2], u = s[3], v = s[4], r = s[5];
  State d;
  d[0] = std::cos(psi) * u - std::sin(psi) * v;
  d[1] = std::sin(psi) * u + std::cos(psi) * v;
  d[2] = r;
  d[3] = (tau[0] + h.m22 * v * r - h.Xu * u - h.Xuu * std::abs(u) * u) / h.m11;
  d[4] = (tau[1] - h.m11 * u * r - h.Yv * v - h.Yvv * std::abs(v) * v) / h.m22;
  d[5] = (tau[2] - (h.m22 - h.m11) * u * v - h.Nr * r - h.Nrr * std::abs(r) * r) / h.m33;
  return d;
}

inline State Rk4(const HullParams& h, const State& s, const std::array<double, 3>& tau, double dt) {
  const auto add = [](const State& a, const State& b, double k) {
    State o;
    for (int i = 0; i < 6; ++i) o[i] = a[i] + k * b[i];
    return o;
  };
  const State k1 = Derivative(h, s, tau), k2 = Derivative(h, add(s, k1, dt / 2), tau),
              k3 = Derivative(h, add(s, k2, dt / 2), tau), k4 = Derivative(h, add(s, k3, dt), tau);
  State o;
  for (int i = 0; i < 6; ++i) o[i] = s[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return o;
}

// The sensor noise: 2 cm, 0.002 rad, 0.01 m/s, 0.002 rad/s.
inline constexpr std::array<double, 6> kForeignNoise = {0.02, 0.02, 0.002, 0.01, 0.01, 0.002};

// A PRBS experiment: τ_x ∈ {0.5, 2} N and τ_n ∈ {−0.2, 0.2} N m, each
// switching with probability ½ every 2 s; τ_y = 0.
inline IdentificationLog MakeForeignLog(const HullParams& h, double rate_hz, double duration_s,
                                        double noise_scale, std::uint64_t seed) {
  Xorshift rng;
  rng.s ^= seed * 0x9E3779B97F4A7C15ull;
  const double Ts = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(std::lround(duration_s * rate_hz)) + 1;
  const auto hold = static_cast<std::size_t>(std::lround(2.0 * rate_hz));
  IdentificationLog log;
  log.name = "foreign";
  log.measured.fill(true);
  State s{0, 0, 0, 0.5, 0, 0};
  std::array<double, 3> tau{2.0, 0.0, 0.2};
  constexpr int kSub = 100;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % hold == 0) {
      if (rng.Uniform() < 0.5) tau[0] = tau[0] > 1 ? 0.5 : 2.0;
      if (rng.Uniform() < 0.5) tau[2] = -tau[2];
    }
    log.t.push_back(k * Ts);
    log.tau_b.emplace_back(tau[0], tau[1], tau[2]);
    Vec6d z;
    for (int c = 0; c < 6; ++c) z[c] = s[c] + noise_scale * kForeignNoise[c] * rng.Normal();
    log.z.push_back(z);
    for (int i = 0; i < kSub; ++i) s = Rk4(h, s, tau, Ts / kSub);
  }
  return log;
}

}  // namespace usvtune::testing
