// Forward sensitivities of the RK4 free run of a shooting segment
// (equations.md §13.3, (13.1b)): the Jacobian of the integrated state with respect
// to the θ block q (log masses, damping), the bias b, the log input gain
// log g (input_gain.h) and the segment's initial state s, in doubles.
//
// The RK4 map x_k+1 = Φ(x_k; q, b) is differentiated exactly, stage by
// stage: with K_i = ∂k_i/∂(q, b, s), each stage k_i = f(x + a_i h k_i−1)
// gives K_i = A(x_i) (S + a_i h K_i−1) + G(x_i), where A = ∂f/∂x and
// G = ∂f/∂(q, b), and S_k+1 = S_k + h/6 (K1 + 2K2 + 2K3 + K4). This is the
// derivative automatic differentiation of the same RK4 computes (to
// rounding), at a fraction of its cost: the Jacobian of ν̇ has 9 nonzeros
// and that of η̇ 7, where a ceres::Jet<21> carries 21 derivatives through
// every arithmetic operation (benchmarks/RESULTS.md "Identification").
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "core/model/vessel_model.h"

namespace usvtune {

// Columns of the sensitivity: q (9), then b (3) when estimated, then
// log g (3) when estimated, then s (6).
template <bool kBias, bool kGain = false>
struct SensitivityLayout {
  static constexpr int kTheta = 0;
  static constexpr int kBiasCol = HullParams::kSize;
  static constexpr int kGainCol = kBiasCol + (kBias ? 3 : 0);
  static constexpr int kState = kGainCol + (kGain ? 3 : 0);
  static constexpr int kCols = kState + 6;
  using Matrix = Eigen::Matrix<double, 6, kCols, Eigen::RowMajor>;
};

// ẋ = f(x) (the model of core/model/vessel_model.h, bit for bit) and
// ∂ẋ/∂(q, b, log g, s) = A S + G for the sensitivity S of x. `tau` is the
// whole input g ∘ τ + b, `gained` its part g ∘ τ (used only with kGain).
template <bool kBias, bool kGain = false>
Vec6<double> DerivativeWithSensitivity(const HullParams& p, const Vec6<double>& x,
                                       const Vec3<double>& tau, const Vec3<double>& gained,
                                       const typename SensitivityLayout<kBias, kGain>::Matrix& S,
                                       typename SensitivityLayout<kBias, kGain>::Matrix* dS) {
  using L = SensitivityLayout<kBias, kGain>;
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  const Vec3<double> nu = x.tail<3>();
  const Vec6<double> f = VesselDerivative<double>(p, c, s, nu, tau);
  const double u = x[3], v = x[4], r = x[5];
  const double au = std::abs(u), av = std::abs(v), ar = std::abs(r);
  const double i1 = 1.0 / p.m11, i2 = 1.0 / p.m22, i3 = 1.0 / p.m33;
  const double dm = p.m22 - p.m11;
  // A: η̇ = J(ψ) ν (∂/∂ψ, ∂/∂ν), ν̇ = M⁻¹ (τ − C(ν)ν − D(ν)ν) (∂/∂ν; d|u|u/du = 2|u|).
  dS->row(0) = -f[1] * S.row(2) + c * S.row(3) - s * S.row(4);
  dS->row(1) = f[0] * S.row(2) + s * S.row(3) + c * S.row(4);
  dS->row(2) = S.row(5);
  dS->row(3) = (-(p.Xu + 2 * p.Xuu * au) * i1) * S.row(3) + (p.m22 * r * i1) * S.row(4) +
               (p.m22 * v * i1) * S.row(5);
  dS->row(4) = (-p.m11 * r * i2) * S.row(3) + (-(p.Yv + 2 * p.Yvv * av) * i2) * S.row(4) +
               (-p.m11 * u * i2) * S.row(5);
  dS->row(5) = (-dm * v * i3) * S.row(3) + (-dm * u * i3) * S.row(4) +
               (-(p.Nr + 2 * p.Nrr * ar) * i3) * S.row(5);
  // G: a log mass q = log m scales its row, ∂(rhs/m)/∂q = −rhs/m = −ν̇, and
  // enters the Coriolis terms of the others as m ∂/∂m.
  (*dS)(3, 0) -= f[3];
  (*dS)(3, 1) += p.m22 * v * r * i1;
  (*dS)(3, 3) -= u * i1;
  (*dS)(3, 6) -= au * u * i1;
  (*dS)(4, 0) -= p.m11 * u * r * i2;
  (*dS)(4, 1) -= f[4];
  (*dS)(4, 4) -= v * i2;
  (*dS)(4, 7) -= av * v * i2;
  (*dS)(5, 0) += p.m11 * u * v * i3;
  (*dS)(5, 1) -= p.m22 * u * v * i3;
  (*dS)(5, 2) -= f[5];
  (*dS)(5, 5) -= r * i3;
  (*dS)(5, 8) -= ar * r * i3;
  if constexpr (kBias) {
    (*dS)(3, L::kBiasCol + 0) += i1;
    (*dS)(4, L::kBiasCol + 1) += i2;
    (*dS)(5, L::kBiasCol + 2) += i3;
  }
  if constexpr (kGain) {
    // ∂(g_i τ_i / m_i)/∂log g_i = g_i τ_i / m_i (equations.md §13.8).
    (*dS)(3, L::kGainCol + 0) += gained[0] * i1;
    (*dS)(4, L::kGainCol + 1) += gained[1] * i2;
    (*dS)(5, L::kGainCol + 2) += gained[2] * i3;
  }
  return f;
}

// One sample interval of StepVessel (shooting_residual.h) with the
// sensitivity carried along: x is updated by the same expressions as
// Rk4Step, so it equals StepVessel<double> bit for bit. `tau` = g ∘ τ + b,
// `gained` = g ∘ τ as in DerivativeWithSensitivity.
template <bool kBias, bool kGain = false>
void StepVesselWithSensitivity(const HullParams& p, const Vec3<double>& tau,
                               const Vec3<double>& gained, double dt, int substeps, Vec6<double>* x,
                               typename SensitivityLayout<kBias, kGain>::Matrix* S) {
  using M = typename SensitivityLayout<kBias, kGain>::Matrix;
  const double h = dt / substeps;
  const double half = h / 2.0;
  M K1, K2, K3, K4;
  for (int i = 0; i < substeps; ++i) {
    const Vec6<double> k1 = DerivativeWithSensitivity<kBias, kGain>(p, *x, tau, gained, *S, &K1);
    const Vec6<double> k2 = DerivativeWithSensitivity<kBias, kGain>(
        p, Vec6<double>(*x + half * k1), tau, gained, M(*S + half * K1), &K2);
    const Vec6<double> k3 = DerivativeWithSensitivity<kBias, kGain>(
        p, Vec6<double>(*x + half * k2), tau, gained, M(*S + half * K2), &K3);
    const Vec6<double> k4 = DerivativeWithSensitivity<kBias, kGain>(
        p, Vec6<double>(*x + h * k3), tau, gained, M(*S + h * K3), &K4);
    *x = *x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    *S = *S + (h / 6.0) * (K1 + 2.0 * K2 + 2.0 * K3 + K4);
  }
}

}  // namespace usvtune
