// Linearized discrete closed loop of one ADRC channel (equations.md §11 pre-check).
//
// Plant: the double integrator ÿ = κ b0 U, sampled with the input held
// (κ = b/b̂ is the input-gain mismatch, e.g. m̂/m = 1/1.2 for the paper's
// ×1.2 masses), measured as y = p or, for the N-variants, as the trapezoid
// integral y_I. Observer: the discrete ESO of equations.md §8 in its form. Law:
// U = (−Kp p̂ − Kd v̂ − f̂) / b0 (reference zero: stability does not depend
// on it). The loop is stable iff the spectral radius of the returned
// transition matrix is < 1.
//
// State order: [p, v, ẑ], with ẑ the estimate U_k is computed from. For the
// N-variants the loop also carries y_I, and shifting y_I and p̂_I by the same
// constant changes nothing: that neutral mode (eigenvalue exactly 1) says
// nothing about stability, so the returned matrix is written in the
// coordinates δ = p̂_I − y_I, where y_I decouples, and y_I is dropped.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "core/control/control_law.h"
#include "core/control/pid_law.h"
#include "core/estimation/eso_design.h"

namespace usvtune {

// U_k = −K ẑ_k: the law at r = 0 on the observer's estimates (p̂, v̂, f̂ at
// PositionIndex, +1, +2), K = [Kp, Kd, 1] / b0.
inline Eigen::RowVectorXd ChannelFeedbackGain(const ObserverSpec& spec, const ChannelLaw& law,
                                              int n) {
  const int ip = PositionIndex(spec.kind);
  Eigen::RowVectorXd K = Eigen::RowVectorXd::Zero(n);
  K[ip] = law.kp / law.b0;
  K[ip + 1] = law.kd / law.b0;
  K[ip + 2] = 1.0 / law.b0;
  return K;
}

inline MatX<double> ChannelClosedLoop(const DiscreteEso<double>& eso, const ObserverSpec& spec,
                                      const ChannelLaw& law, double kappa, double Ts) {
  const int n = static_cast<int>(eso.Ad.rows());
  const bool integral = IsIntegralVariant(spec.kind);
  const int np = integral ? 3 : 2;  // plant states
  const int N = np + n;

  const Eigen::RowVectorXd K = ChannelFeedbackGain(spec, law, n);

  // Plant x_{k+1} = Φ x_k + Γ U_k (exact ZOH of ÿ = κ b0 U), plus the
  // trapezoid y_I,k+1 = y_I,k + Ts (p_k + p_k+1)/2.
  MatX<double> Phi = MatX<double>::Identity(np, np);
  Eigen::VectorXd Gam = Eigen::VectorXd::Zero(np);
  Phi(0, 1) = Ts;
  Gam[0] = 0.5 * Ts * Ts * kappa * law.b0;
  Gam[1] = Ts * kappa * law.b0;
  if (integral) {
    // y_I,k+1 = y_I,k + Ts/2 (p_k + p_k + Ts v_k + Γ0 U_k)
    Phi(2, 0) = Ts;
    Phi(2, 1) = 0.5 * Ts * Ts;
    Gam[2] = 0.5 * Ts * Gam[0];
  }
  Eigen::RowVectorXd Cy = Eigen::RowVectorXd::Zero(np);  // measured plant output
  Cy[integral ? 2 : 0] = 1.0;
  Eigen::RowVectorXd C = Eigen::RowVectorXd::Zero(n);
  C[0] = 1.0;

  // Rows of s_{k+1} = M s_k, s = [x; ẑ].
  MatX<double> M = MatX<double>::Zero(N, N);
  M.topLeftCorner(np, np) = Phi;
  M.topRightCorner(np, n) = -Gam * K;
  // Observer prior z̄_{k+1} = A_d ẑ_k + B_d U_k = (A_d − B_d K) ẑ_k.
  const MatX<double> prior = eso.Ad - eso.Bd * K;
  if (eso.form == ObserverForm::kCurrent) {
    // ẑ_{k+1} = z̄_{k+1} + L (y_{k+1} − C z̄_{k+1}), y_{k+1} = Cy x_{k+1}.
    const MatX<double> IminusLC = MatX<double>::Identity(n, n) - eso.L * C;
    M.bottomLeftCorner(n, np) = eso.L * (Cy * Phi);
    M.bottomRightCorner(n, n) = IminusLC * prior + eso.L * (Cy * (-Gam * K));
  } else {
    // ẑ_{k+1} = z̄_{k+1} + L (y_k − C ẑ_k).
    M.bottomLeftCorner(n, np) = eso.L * Cy;
    M.bottomRightCorner(n, n) = prior - eso.L * C;
  }
  if (!integral) return M;
  // s' = T s with δ = p̂_I − y_I in place of p̂_I; then nothing depends on y_I.
  MatX<double> T = MatX<double>::Identity(N, N);
  T(np, 2) = -1.0;
  MatX<double> Tinv = MatX<double>::Identity(N, N);
  Tinv(np, 2) = 1.0;
  const MatX<double> Mt = T * M * Tinv;
  std::vector<int> keep;
  for (int i = 0; i < N; ++i)
    if (i != 2) keep.push_back(i);
  MatX<double> R(N - 1, N - 1);
  for (int i = 0; i < N - 1; ++i)
    for (int j = 0; j < N - 1; ++j) R(i, j) = Mt(keep[i], keep[j]);
  return R;
}

// The PID of equations.md §15 on the same sampled plant ÿ = κ U (U is an
// acceleration, b0 = 1), r = 0, no limit active (U_applied = U, so the
// back-calculation term of (15.3) vanishes). The filter (15.1) is written
// with one state q_k = a D_k−1 − c e_k−1, c = Kd (1 − a)/Ts, so that
// D_k = q_k + c e_k and q_k+1 = a q_k + (a − 1) c e_k (its minimal
// realisation: the pair (D_k−1, e_k−1) would add a spurious zero mode).
// State order [p, v, I, q]; e_k = −p_k.
inline Eigen::Matrix4d ChannelPidClosedLoop(const PidGains& g, double kappa, double Ts) {
  const double a = 1.0 / (1.0 + g.omegaf * Ts);
  const double c = g.kd * (1.0 - a) / Ts;
  // U_k = Kp e_k + I_k + D_k = G s_k.
  const Eigen::RowVector4d G(-(g.kp + c), 0.0, 1.0, 1.0);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(0, 0) = 1.0;
  M(0, 1) = Ts;
  M.row(0) += 0.5 * Ts * Ts * kappa * G;
  M(1, 1) = 1.0;
  M.row(1) += Ts * kappa * G;
  M(2, 0) = -g.ki * Ts;
  M(2, 2) = 1.0;
  M(3, 0) = (1.0 - a) * c;
  M(3, 3) = a;
  return M;
}

inline double SpectralRadius(const MatX<double>& M) {
  Eigen::EigenSolver<MatX<double>> es(M, /*computeEigenvectors=*/false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace usvtune
