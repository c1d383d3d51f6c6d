#include "analysis/loop_analysis.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/control/linear_analysis.h"

namespace usvtune {
namespace {

using cd = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A discrete SISO system x+ = A x + B y, u = C x + D y.
struct Siso {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;

  cd At(cd z) const {
    const int n = static_cast<int>(A.rows());
    const Eigen::MatrixXcd zI_A = z * Eigen::MatrixXcd::Identity(n, n) - A.cast<cd>();
    const Eigen::VectorXcd x = zI_A.partialPivLu().solve(B.cast<cd>());
    return (C.cast<cd>() * x)(0) + D;
  }
};

// The controller from the measured position p_k to C(z) with U = −C(z) p:
// the observer with U_k = −K ẑ_k fed back (the law at r = 0), preceded for
// the N-variants by the trapezoid y_I,k = y_I,k−1 + Ts (p_k−1 + p_k)/2.
Siso Controller(const DiscreteEso<double>& eso, const ObserverSpec& spec, const ChannelLaw& law,
                double Ts) {
  const int n = static_cast<int>(eso.Ad.rows());
  const Eigen::RowVectorXd K = ChannelFeedbackGain(spec, law, n);
  Eigen::RowVectorXd Cm = Eigen::RowVectorXd::Zero(n);
  Cm[0] = 1.0;
  const Eigen::MatrixXd prior = eso.Ad - eso.Bd * K;  // z̄_{k+1} = (A_d − B_d K) ẑ_k
  Siso c;
  if (eso.form == ObserverForm::kCurrent) {
    // State ẑ_{k−1}: ẑ_k = (I − L C)(A_d − B_d K) ẑ_{k−1} + L y_k, U_k = −K ẑ_k.
    const Eigen::MatrixXd post = (Eigen::MatrixXd::Identity(n, n) - eso.L * Cm) * prior;
    c.A = post;
    c.B = eso.L;
    c.C = K * post;
    c.D = (K * eso.L)(0);
  } else {
    // ẑ_{k+1} = (A_d − B_d K − L C) ẑ_k + L y_k, U_k = −K ẑ_k.
    c.A = prior - eso.L * Cm;
    c.B = eso.L;
    c.C = K;
    c.D = 0.0;
  }
  if (!IsIntegralVariant(spec.kind)) return c;
  // In series after the integrator w_{k+1} = w_k + Ts p_k, y_I,k = w_k + Ts/2 p_k.
  Siso s;
  s.A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  s.A(0, 0) = 1.0;
  s.A.bottomLeftCorner(n, 1) = c.B;
  s.A.bottomRightCorner(n, n) = c.A;
  s.B = Eigen::VectorXd(n + 1);
  s.B[0] = Ts;
  s.B.tail(n) = c.B * (0.5 * Ts);
  s.C = Eigen::RowVectorXd(n + 1);
  s.C[0] = c.D;
  s.C.tail(n) = c.C;
  s.D = c.D * 0.5 * Ts;
  return s;
}

// The PID of equations.md §15 at r = 0 (e = −p), no limit active, as U =
// −C(z) p with state [I, q]: I⁺ = I − Ki Ts p, q⁺ = a q − (a − 1) c p,
// U = I + q − (Kp + c) p, c = Kd (1 − a)/Ts. q_k = a D_k−1 + c p_k−1 is the
// filter state of ChannelPid (D_k = q_k − c p_k), the realisation
// ChannelPidClosedLoop uses; C is the negative of that U map.
Siso PidController(const PidGains& g, double Ts) {
  const double a = 1.0 / (1.0 + g.omegaf * Ts);
  const double c = g.kd * (1.0 - a) / Ts;
  Siso s;
  s.A = Eigen::Matrix2d{{1.0, 0.0}, {0.0, a}};
  s.B = Eigen::Vector2d(-g.ki * Ts, -(a - 1.0) * c);
  // U = −(C x + D p): C = −[1, 1], D = Kp + c.
  s.C = Eigen::RowVector2d(-1.0, -1.0);
  s.D = g.kp + c;
  return s;
}

// ZOH of g/s² from U to p: g Ts² (z + 1) / (2 (z − 1)²).
cd Plant(double g, double Ts, cd z) {
  return g * Ts * Ts * (z + 1.0) / (2.0 * (z - 1.0) * (z - 1.0));
}

// The closed loop with the noise sample entering the measurement, state
// [p, v, controller], and its output U; used for the H2 norm.
struct ClosedLoop {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;  // noise input
  Eigen::RowVectorXd C;
  double D = 0.0;
};

ClosedLoop Close(const Siso& c, double g, double Ts) {
  const int nc = static_cast<int>(c.A.rows());
  Eigen::Matrix2d Ap;
  Ap << 1.0, Ts, 0.0, 1.0;
  const Eigen::Vector2d Bp(0.5 * Ts * Ts * g, Ts * g);
  // y = p + n; U = −(C x_c + D y).
  ClosedLoop cl;
  cl.A = Eigen::MatrixXd::Zero(2 + nc, 2 + nc);
  cl.A.topLeftCorner(2, 2) = Ap;
  cl.A.topLeftCorner(2, 1) -= Bp * c.D;
  cl.A.topRightCorner(2, nc) = -Bp * c.C;
  cl.A.bottomLeftCorner(nc, 1) = c.B;
  cl.A.bottomRightCorner(nc, nc) = c.A;
  cl.B = Eigen::VectorXd::Zero(2 + nc);
  cl.B.head(2) = -Bp * c.D;
  cl.B.tail(nc) = c.B;
  cl.C = Eigen::RowVectorXd::Zero(2 + nc);
  cl.C[0] = -c.D;
  cl.C.tail(nc) = -c.C;
  cl.D = -c.D;
  return cl;
}

// Σ h_k² of the impulse response h_0 = D, h_k = C A^(k−1) B, summed step by
// step until h_k² has stayed below 1e-32 of the sum for 1000 steps (the
// state itself need not decay: the N-variants' loop keeps a mode at z = 1
// that the noise reaches and U does not); +inf when it has not within 10⁷
// steps or overflows. Not the doubling W ← W + A^(2^k) W (A^(2^k))ᵀ it replaces: the
// ESO's closed loop has an n-fold pole (a Jordan block), and squaring its
// powers amplified the rounding until the computed A^(2^k) grew although
// ρ(A) < 1, so the sum diverged (1.8e19 for loop_analysis_test's NLESO in a
// native build, null or 5e100 for a tune_robust channel; benchmarks/
// RESULTS.md, "h1-nativeon"). Here each step multiplies by A itself. The
// dot products are plain loops: Eigen's reductions follow the packet width,
// its column-major matrix-vector product sums each row in column order.
double H2Norm(const ClosedLoop& cl) {
  constexpr long kMaxSteps = 10'000'000;
  const int n = static_cast<int>(cl.A.rows());
  Eigen::VectorXd x = cl.B, next(n);
  const auto dot = [n](const auto& a, const auto& b) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
  };
  double sum = cl.D * cl.D;
  int quiet = 0;  // steps in a row with h_k² ≤ 1e-32 Σ
  for (long k = 0; k < kMaxSteps; ++k) {
    const double h = dot(cl.C, x);
    sum += h * h;
    if (!std::isfinite(sum)) return kInf;
    quiet = h * h <= 1e-32 * sum ? quiet + 1 : 0;
    if (quiet == 1000) return std::sqrt(sum);
    next.noalias() = cl.A * x;
    x.swap(next);
  }
  return kInf;
}

// Bisection of f's sign change on [a, b] in log ω.
template <typename F>
double Refine(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = std::sqrt(a * b), fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

// The margins of the loop C(z) P(z) with plant gain g; `stable` is the
// closed loop's spectral radius test, computed by the caller.
LoopMargins Analyze(const Siso& c, double g, double Ts, bool stable,
                    const LoopAnalysisOptions& options) {
  const auto L = [&](double w) {
    const cd z = std::polar(1.0, w * Ts);
    return c.At(z) * Plant(g, Ts, z);
  };
  LoopMargins m;
  m.closed_loop_stable = stable;

  const double w_hi = std::numbers::pi / Ts * (1.0 - 1e-9), w_lo = 1e-4 * w_hi;
  const int N = std::max(options.grid_points, 16);
  std::vector<double> w(N);
  std::vector<cd> cz(N), l(N);  // C and L on the grid
  for (int i = 0; i < N; ++i) {
    w[i] = w_lo * std::pow(w_hi / w_lo, double(i) / (N - 1));
    const cd z = std::polar(1.0, w[i] * Ts);
    cz[i] = c.At(z);
    l[i] = cz[i] * Plant(g, Ts, z);
  }
  m.gain_margin_db = kInf;
  m.gain_reduction_margin_db = -kInf;
  m.phase_crossover_rad_s = kNaN;
  m.phase_margin_deg = m.gain_crossover_rad_s = m.delay_margin_s = kNaN;
  const auto gain_db = [](cd v) { return -20.0 * std::log10(std::abs(v)); };
  for (int i = 0; i + 1 < N; ++i) {
    // Phase crossover: L crosses the negative real axis.
    const auto im = [&](double x) { return L(x).imag(); };
    if ((l[i].imag() < 0) != (l[i + 1].imag() < 0) && (l[i].real() < 0 || l[i + 1].real() < 0)) {
      const double wc = Refine(im, w[i], w[i + 1]);
      const cd at = L(wc);
      if (at.real() < 0) {
        const double db = gain_db(at);
        if (db > 0 && db < m.gain_margin_db) {
          m.gain_margin_db = db;
          m.phase_crossover_rad_s = wc;
        }
        if (db <= 0) m.gain_reduction_margin_db = std::max(m.gain_reduction_margin_db, db);
      }
    }
    // Gain crossover: |L| crosses 1.
    const auto mag = [&](double x) { return std::log(std::abs(L(x))); };
    if ((std::abs(l[i]) < 1) != (std::abs(l[i + 1]) < 1)) {
      const double wc = Refine(mag, w[i], w[i + 1]);
      const double pm = std::arg(-L(wc));  // 180° + ∠L, wrapped to (−π, π]
      const double pm_deg = pm * 180.0 / std::numbers::pi;
      // The smallest margin is the crossover nearest −1, the smallest |PM|
      // (MATLAB's margin does the same). By the signed value, a crossover
      // with L near +1 (PM −163° for tune_robust's NHESO) won over one at
      // 32°, and the margin read as lost on a loop that is stable.
      if (std::isnan(m.phase_margin_deg) || std::abs(pm_deg) < std::abs(m.phase_margin_deg)) {
        m.phase_margin_deg = pm_deg;
        m.gain_crossover_rad_s = wc;
      }
      if (pm > 0 && (std::isnan(m.delay_margin_s) || pm / wc < m.delay_margin_s))
        m.delay_margin_s = pm / wc;
    }
  }
  for (int i = 0; i < N; ++i) {
    m.ms = std::max(m.ms, std::abs(1.0 / (1.0 + l[i])));
    m.mt = std::max(m.mt, std::abs(l[i] / (1.0 + l[i])));
    m.noise_hinf = std::max(m.noise_hinf, std::abs(cz[i] / (1.0 + l[i])));
  }
  m.noise_h2 = m.closed_loop_stable ? H2Norm(Close(c, g, Ts)) : kInf;
  return m;
}

}  // namespace

std::complex<double> ChannelLoopGain(const DiscreteEso<double>& eso, const ObserverSpec& spec,
                                     const ChannelLaw& law, double kappa, double Ts, double omega) {
  const cd z = std::polar(1.0, omega * Ts);
  return Controller(eso, spec, law, Ts).At(z) * Plant(kappa * law.b0, Ts, z);
}

LoopMargins AnalyzeChannelLoop(const DiscreteEso<double>& eso, const ObserverSpec& spec,
                               const ChannelLaw& law, double kappa, double Ts,
                               const LoopAnalysisOptions& options) {
  const bool stable = SpectralRadius(ChannelClosedLoop(eso, spec, law, kappa, Ts)) < 1.0;
  return Analyze(Controller(eso, spec, law, Ts), kappa * law.b0, Ts, stable, options);
}

std::complex<double> PidChannelLoopGain(const PidGains& gains, double kappa, double Ts,
                                        double omega) {
  const cd z = std::polar(1.0, omega * Ts);
  return PidController(gains, Ts).At(z) * Plant(kappa, Ts, z);
}

LoopMargins AnalyzePidChannelLoop(const PidGains& gains, double kappa, double Ts,
                                  const LoopAnalysisOptions& options) {
  const bool stable = SpectralRadius(ChannelPidClosedLoop(gains, kappa, Ts)) < 1.0;
  return Analyze(PidController(gains, Ts), kappa, Ts, stable, options);
}

}  // namespace usvtune
