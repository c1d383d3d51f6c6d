#include "optimizers/identification/equation_error.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimizers/identification/savitzky_golay.h"

namespace usvtune {

namespace {

// The half window of a fixed window_s: round(window / 2 Ts), at least 2,
// at most what the log holds.
int FixedHalfWindow(double window_s, double dt, std::size_t n) {
  const int m = std::max(2, static_cast<int>(std::lround(0.5 * window_s / dt)));
  return std::min<int>(m, static_cast<int>((n - 1) / 2));
}

}  // namespace

SmoothedLog SmoothLog(const IdentificationLog& log, const SmoothingOptions& options) {
  const std::size_t n = log.size();
  if (n < 2) throw std::invalid_argument(log.name + ": fewer than 2 samples");
  const double dt = (log.t.back() - log.t.front()) / double(n - 1);
  const int m_state = FixedHalfWindow(options.window_s.value_or(kStateWindow_s), dt, n);
  // The automatic window's bounds (equations.md §13.2): a few samples, a
  // tenth of the log; a log too short for them keeps the fixed rule.
  const int m_min = std::max(kMinAutoHalfWindow, (options.order + 1) / 2);
  const int m_max = std::min(static_cast<int>((n - 1) / 2),
                             static_cast<int>(std::floor((kMaxAutoWindowFraction * n - 1) / 2)));
  const bool automatic = !options.window_s && m_min <= m_max;
  SmoothedLog out;
  out.x.assign(n, Vec6d::Zero());
  out.x_dot.assign(n, Vec6d::Zero());
  std::vector<double> y(n);
  for (int c = 0; c < kIdentChannels; ++c) {
    if (!log.measured[c]) continue;
    for (std::size_t k = 0; k < n; ++k) y[k] = log.z[k][c];
    out.noise_std[c] = DifferenceNoiseStd(y);
    const int order = std::min(options.order, 2 * m_state);
    const std::vector<double> s = SavitzkyGolay(y, dt, m_state, order, 0);
    std::vector<double> d = SavitzkyGolay(y, dt, m_state, order, 1);
    out.half_window[c] = m_state;
    // A measured velocity's derivative, the regressor of ν̇ in (13.1), gets
    // the window its noise asks for, and its DOF the filtered regression.
    if (automatic && c >= 3) {
      const int m =
          ChooseSavitzkyGolayWindow(y, dt, options.order, 1, m_min, m_max, kMaxDerivativeNoiseRatio)
              .half_window;
      d = SavitzkyGolay(y, dt, m, options.order, 1);
      out.half_window[c] = m;
      out.filtered[c - 3] = true;
      // G_j = −Σ_{i ≤ j} c_i: then Σ_j c_j ν_{k+j} = Σ_j G_j Δν_{k+j}.
      const std::vector<double> w = SavitzkyGolayCentreWeights(m, options.order, 1);
      std::vector<double>& g = out.kernel[c - 3];
      g.assign(2 * m, 0.0);
      double acc = 0.0;
      for (int j = 0; j < 2 * m; ++j) g[j] = acc -= w[j];
    }
    for (std::size_t k = 0; k < n; ++k) {
      out.x[k][c] = s[k];
      out.x_dot[k][c] = d[k];
    }
  }
  const bool xy = log.measured[0] && log.measured[1];
  for (std::size_t k = 0; k < n; ++k) {
    Vec6d& x = out.x[k];
    const Vec6d& xd = out.x_dot[k];
    // Heading from course minus drift angle, when only x, y and u, v say it.
    if (!log.measured[2] && xy && log.measured[3] && log.measured[4])
      x[2] = std::atan2(xd[1], xd[0]) - std::atan2(x[4], x[3]);
    if (xy) {
      const double c = std::cos(x[2]), s = std::sin(x[2]);
      const double u = c * xd[0] + s * xd[1], v = -s * xd[0] + c * xd[1];
      if (!log.measured[3]) x[3] = u;
      if (!log.measured[4]) x[4] = v;
    }
    if (!log.measured[5] && log.measured[2]) x[5] = xd[2];
  }
  // ν̇ of channels that were derived rather than measured.
  for (int c = 3; c < 6; ++c) {
    if (log.measured[c]) continue;
    for (std::size_t k = 0; k < n; ++k) y[k] = out.x[k][c];
    const std::vector<double> d =
        SavitzkyGolay(y, dt, m_state, std::min(options.order, 2 * m_state), 1);
    for (std::size_t k = 0; k < n; ++k) out.x_dot[k][c] = d[k];
    out.half_window[c] = m_state;
  }
  return out;
}

namespace {

// The rows of (13.1) at ν = (u, v, r) without the ν̇ terms (the masses'
// own columns are left 0): θ = [m11, m22, m33, Xu, Yv, Nr, Xuu, Yvv, Nrr].
void Regressors(double u, double v, double r, double (&regs)[3][HullParams::kSize]) {
  const double rx[HullParams::kSize] = {0, -v * r, 0, u, 0, 0, std::abs(u) * u, 0, 0};
  const double ry[HullParams::kSize] = {u * r, 0, 0, 0, v, 0, 0, std::abs(v) * v, 0};
  const double rn[HullParams::kSize] = {-u * v, u * v, 0, 0, 0, r, 0, 0, std::abs(r) * r};
  std::copy_n(rx, HullParams::kSize, regs[0]);
  std::copy_n(ry, HullParams::kSize, regs[1]);
  std::copy_n(rn, HullParams::kSize, regs[2]);
}

// Each DOF's time constant m_i / (D_i + 2 D_ii s_i) at the largest smoothed
// speed s_i is kept ≥ kMinTimeConstantSamples · Ts: the mass is raised, or,
// with the mass fixed, both damping terms are scaled down. Fixed values are
// never moved.
void ApplyTimeConstantFloor(const std::vector<IdentificationLog>& logs,
                            const std::vector<SmoothedLog>& smoothed,
                            const std::array<std::optional<double>, HullParams::kSize>& fixed,
                            EquationErrorResult* out) {
  double Ts = 0.0;
  Eigen::Vector3d speed = Eigen::Vector3d::Zero();
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const std::size_t n = logs[l].size();
    if (n >= 2) Ts = std::max(Ts, (logs[l].t.back() - logs[l].t.front()) / double(n - 1));
    for (const Vec6d& x : smoothed[l].x) speed = speed.cwiseMax(x.tail<3>().cwiseAbs());
  }
  const double tau_min = kMinTimeConstantSamples * Ts;
  HullParams& th = out->theta;
  for (int i = 0; i < 3; ++i) {
    const double damping = th[3 + i] + 2 * th[6 + i] * speed[i];
    if (!(th[i] < tau_min * damping)) continue;
    if (!fixed[i]) {
      th[i] = tau_min * damping;
      out->floored[i] = true;
    } else if (!fixed[3 + i] || !fixed[6 + i]) {
      const double scale = th[i] / (tau_min * damping);
      if (!fixed[3 + i]) th[3 + i] *= scale;
      if (!fixed[6 + i]) th[6 + i] *= scale;
      out->floored[i] = true;
    }
  }
}

}  // namespace

EquationErrorResult EquationErrorEstimate(
    const std::vector<IdentificationLog>& logs, const std::vector<SmoothedLog>& smoothed,
    const std::vector<std::size_t>& end,
    const std::array<std::optional<double>, HullParams::kSize>& fixed, bool estimate_bias) {
  constexpr int P = HullParams::kSize;
  const int nb = estimate_bias ? 3 : 0;
  std::size_t rows = 0;
  for (std::size_t e : end) rows += 3 * e;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, P + nb);
  Eigen::VectorXd b(rows);
  // Each DOF's rows are divided by its RMS force so that the three
  // equations weigh alike whatever their units.
  Eigen::Vector3d tau_ss = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (std::size_t l = 0; l < logs.size(); ++l)
    for (std::size_t k = 0; k < end[l]; ++k, ++count) tau_ss += logs[l].tau_b[k].cwiseAbs2();
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) {
    const double rms = std::sqrt(tau_ss[i] / std::max<std::size_t>(count, 1));
    w[i] = rms > 0 ? 1.0 / rms : 1.0;
  }
  std::size_t row = 0;
  // The columns of each DOF's row other than its mass (Regressors).
  constexpr std::array<std::array<int, 4>, 3> kCols = {
      {{1, 3, 6, -1}, {0, 4, 7, -1}, {0, 1, 5, 8}}};
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const IdentificationLog& log = logs[l];
    const SmoothedLog& sm = smoothed[l];
    // A filtered DOF's terms over each interval [a, a + 1]: the trapezoid
    // mean of the row at the measured ν itself (G averages its noise, and
    // a product of independent noises has mean 0), except |ν_i|ν_i, whose
    // mean under noise is ≈ 2σ√(2/π) ν_i where |ν_i| ≲ σ (it would alias
    // the linear term): that one from the smoothed state (equations.md §13.2).
    std::array<std::vector<std::array<double, 4>>, 3> mean;
    for (int i = 0; i < 3; ++i) {
      if (!sm.filtered[i]) continue;
      mean[i].assign(log.size() - 1, {});
      double prev[4] = {};
      for (std::size_t a = 0; a < log.size(); ++a) {
        double nu[3];
        for (int c = 0; c < 3; ++c) nu[c] = log.measured[3 + c] ? log.z[a][3 + c] : sm.x[a][3 + c];
        double regs[3][P];
        Regressors(nu[0], nu[1], nu[2], regs);
        const double s = sm.x[a][3 + i];
        regs[i][6 + i] = std::abs(s) * s;
        double cur[4] = {};
        for (int q = 0; q < 4; ++q)
          if (kCols[i][q] >= 0) cur[q] = regs[i][kCols[i][q]];
        if (a > 0)
          for (int q = 0; q < 4; ++q) mean[i][a - 1][q] = 0.5 * (prev[q] + cur[q]);
        std::copy_n(cur, 4, prev);
      }
    }
    for (std::size_t k = 0; k < end[l]; ++k) {
      const Vec6d& x = sm.x[k];
      const Vec6d& xd = sm.x_dot[k];
      const Eigen::Vector3d& tau = log.tau_b[k];
      double regs[3][P];
      Regressors(x[3], x[4], x[5], regs);
      for (int i = 0; i < 3; ++i, ++row) {
        double* reg = regs[i];
        double rhs = tau[i];
        if (sm.filtered[i]) {
          // (13.0b): Σ_j G_j over the intervals [k + j, k + j + 1], j = −m
          // … m − 1, τ held over each. A sample whose window leaves the
          // estimation part gives no row.
          const std::vector<double>& g = sm.kernel[i];
          const std::size_t m = g.size() / 2;
          if (k < m || k + m >= end[l]) {
            A.row(row).setZero();
            b[row] = 0.0;
            continue;
          }
          double acc[4] = {};
          rhs = 0.0;
          for (std::size_t j = 0; j < 2 * m; ++j) {
            const std::array<double, 4>& f = mean[i][k + j - m];
            for (int q = 0; q < 4; ++q) acc[q] += g[j] * f[q];
            rhs += g[j] * log.tau_b[k + j - m][i];
          }
          for (int q = 0; q < 4; ++q)
            if (kCols[i][q] >= 0) reg[kCols[i][q]] = acc[q];
        }
        reg[i] = xd[3 + i];  // the mass's regressor ν̇ (zero in Regressors)
        for (int p = 0; p < P; ++p) A(row, p) = w[i] * reg[p];
        if (nb) A(row, P + i) = -w[i];
        b[row] = w[i] * rhs;
      }
    }
  }
  // Fixed parameters move to the right-hand side; their columns go.
  std::vector<int> free_cols;
  for (int p = 0; p < P; ++p) {
    if (fixed[p]) {
      b -= A.col(p) * *fixed[p];
    } else {
      free_cols.push_back(p);
    }
  }
  for (int i = 0; i < nb; ++i) free_cols.push_back(P + i);
  Eigen::MatrixXd Af(rows, free_cols.size());
  for (std::size_t j = 0; j < free_cols.size(); ++j) Af.col(j) = A.col(free_cols[j]);
  // Column scaling, then the minimum-norm solution: an unexcited
  // parameter (a zero column) comes out as 0 instead of garbage.
  Eigen::VectorXd scale(free_cols.size());
  for (std::size_t j = 0; j < free_cols.size(); ++j) {
    const double nrm = Af.col(j).norm();
    scale[j] = nrm > 0 ? 1.0 / nrm : 0.0;
    Af.col(j) *= scale[j];
  }
  Eigen::VectorXd sol = Eigen::VectorXd::Zero(free_cols.size());
  if (!free_cols.empty() && rows > 0) {
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> qr(Af);
    qr.setThreshold(1e-10);
    sol = qr.solve(b).cwiseProduct(scale);
  }
  EquationErrorResult out;
  for (int p = 0; p < P; ++p) out.raw[p] = fixed[p] ? *fixed[p] : 0.0;
  for (std::size_t j = 0; j < free_cols.size(); ++j) {
    if (free_cols[j] < P)
      out.raw[free_cols[j]] = sol[j];
    else
      out.bias[free_cols[j] - P] = sol[j];
  }
  // θ must be positive for the log parameterization. A non-positive or
  // non-finite value (an unexcited parameter, or one swamped by the
  // regressor noise) starts instead at a small fraction of its DOF's mass:
  // damping of 1 % of the mass per second, a mass of 1 % of the largest.
  // With the filtered rows (13.0b) the estimate has no smoothing bias, and
  // a damping term it puts below 0 starts on its bound 0 (a hull without
  // that term): 1 % of the mass there was a detour of 10 more iterations on
  // a noise-free 100 Hz log. An exact 0 is an unexcited column (minimum
  // norm): it keeps the 1 % start, off the bound, so that the covariance
  // names it undetermined rather than at bound.
  std::array<bool, 3> consistent{};
  for (const SmoothedLog& sm : smoothed)
    for (int i = 0; i < 3; ++i) consistent[i] = consistent[i] || sm.filtered[i];
  const double mmax = std::max({out.raw[0], out.raw[1], out.raw[2], 1e-3});
  for (int p = 0; p < P; ++p) {
    double v = out.raw[p];
    if (!(v > 0) || !std::isfinite(v)) {
      const double mass = p < 3 ? mmax : std::max(out.raw[p % 3], 0.01 * mmax);
      v = 0.01 * mass;
      if (p < 3) v = std::max(v, 1e-3);
      if (p >= 3 && consistent[p % 3] && out.raw[p] < 0) v = 0.0;
    }
    out.theta[p] = v;
  }
  ApplyTimeConstantFloor(logs, smoothed, fixed, &out);
  return out;
}

}  // namespace usvtune
