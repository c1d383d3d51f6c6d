// One multiple-shooting segment of the equations.md §13 output-error fit, as a
// templated cost functor (any scalar: double, ceres::Jet) and, for the
// solver, in doubles with its analytic Jacobian (EvaluateWithJacobians,
// forward sensitivities: shooting_sensitivity.h, equations.md (13.1b)).
//
// The segment covers samples i0 … i1 of a log. From its free initial state
// s_j = [η; ν](t_i0) the *same* templated vessel model as the simulator
// (core/model/vessel_model.h VesselDerivative<T>) is integrated with the RK4 of
// core/model/rk4.h, at least `substeps` steps per sample interval and more
// when the current θ has a time constant too short for them (StableSubsteps,
// equations.md §13.3), the logged τ_k (+ the optional bias b) held over
// [t_k, t_k+1), scaled per DOF by the optional input gain g (input_gain.h,
// τ → g ∘ τ + b). Residuals:
//
//   measurement  (x̂_c(t_k) − z_c,k) / σ_c   for each used channel c, at
//                k = i0 … i1 − 1 (… i1 for the last segment of a log);
//   continuity   (x̂(t_i1) − s_j+1) / σ_cont   (6 components), when a next
//                segment starts at i1.
//
// A trial θ far out (a Levenberg–Marquardt step that is then rejected) may
// make the integration blow up; the functor then returns false, which Ceres
// takes as "cannot evaluate here", rather than handing it NaN.
//
// The θ block q holds log m for the three masses, so that a mass is always
// positive, and the six damping coefficients themselves, so that one may
// reach its lower bound 0 (equations.md §13.3; the bounds are Ceres'
// box constraints on q, set by the solver).
// A robust loss, when chosen, is applied per residual inside the functor
// (r → sign(r)·√ρ(r²)), because a Ceres LossFunction would act on the
// whole segment's squared norm at once.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <type_traits>
#include <vector>

#include "core/model/rk4.h"
#include "core/model/vessel_model.h"
#include "optimizers/identification/identification_data.h"
#include "optimizers/identification/shooting_sensitivity.h"

namespace usvtune {

enum class IdentLoss { kNone, kHuber, kCauchy };

// Weights shared by every segment of a fit and updated between fits (the
// noise std re-estimation), so that the cost functions need not be rebuilt.
struct ShootingWeights {
  std::array<double, kIdentChannels> inv_sigma{};       // 1/σ_c; 0 for unused channels
  std::array<double, kIdentChannels> inv_continuity{};  // 1/σ_cont per state component
  IdentLoss loss = IdentLoss::kNone;
  double loss_scale = 3.0;  // δ of the robust loss, in whitened units (σ)
};

struct ShootingSegment {
  const IdentificationLog* log = nullptr;
  std::size_t i0 = 0, i1 = 0;  // first and last sample
  bool has_next = false;       // continuity residuals to s_j+1
  int substeps = 1;            // the fewest RK4 steps per sample interval
  // The largest |u|, |v|, |r| of the log [m/s, m/s, rad/s]: the speed at
  // which the quadratic damping is stiffest (StableSubsteps).
  Eigen::Vector3d max_speed = Eigen::Vector3d::Zero();
  double max_dt = 0.0;                      // the longest sample interval in i0 … i1 [s]
  std::array<bool, kIdentChannels> used{};  // channels with measurement residuals
  const ShootingWeights* weights = nullptr;

  int used_channels() const {
    int n = 0;
    for (bool u : used) n += u;
    return n;
  }
  std::size_t measured_samples() const { return i1 - i0 + (has_next ? 0 : 1); }
  int num_residuals() const {
    return static_cast<int>(measured_samples()) * used_channels() + (has_next ? 6 : 0);
  }
};

// The fastest rate of the linearized ν dynamics at speeds up to `max_speed`
// [1/s] (equations.md §13.3): the damping rates (D_i + 2 D_ii |ν_i|) / m_i
// and the Coriolis couplings m_j |r| / m_i and |m22 − m11| (|u| + |v|) / m33.
// A bound, not an eigenvalue: cheap, and never below the true rate by more
// than the couplings' sum.
inline double FastestRate(const HullParams& p, const Eigen::Vector3d& max_speed) {
  const double u = max_speed[0], v = max_speed[1], r = max_speed[2];
  const double damping = std::max({(p.Xu + 2 * p.Xuu * u) / p.m11, (p.Yv + 2 * p.Yvv * v) / p.m22,
                                   (p.Nr + 2 * p.Nrr * r) / p.m33});
  const double coupling =
      std::max({p.m22 * r / p.m11, p.m11 * r / p.m22, std::abs(p.m22 - p.m11) * (u + v) / p.m33});
  return damping + coupling;
}

// RK4 steps per sample interval dt: at least `min_substeps`, and enough that
// h·λ ≤ 1 for the fastest rate λ of θ (RK4 is stable on the real axis up to
// h·λ ≈ 2.785; at 1 its one-step error on e^{-λh} is below 1 %), so that a
// trial θ with a short time constant is integrated instead of blowing up.
// Capped at kMaxStableSubsteps. With the logged hull's time constants far
// above dt this is `min_substeps`, so a fit at the truth integrates exactly
// like the log.
//
// The cap is also where a fit stops integrating: a trial θ with a time
// constant below dt / kMaxStableSubsteps describes nothing the samples can
// resolve, and the shooting residual rejects it (ResolvableRate) instead of
// integrating it at the cap. (At 256 such trials were integrated, one in the
// first iterations from a poor start took 256 RK4 steps per sample and the
// iteration seconds; 20 rather than 8, which was faster still on the 900 s
// poor start, so that the quarter-sample time constant of
// tests/identification_foreign_log_test.cc, 18 substeps, is integrated:
// benchmarks/RESULTS.md, issue 16 speed.)
inline constexpr int kMaxStableSubsteps = 20;
inline int StableSubsteps(const HullParams& p, const Eigen::Vector3d& max_speed, double dt,
                          int min_substeps) {
  const double need = std::ceil(dt * FastestRate(p, max_speed));
  if (!(need < kMaxStableSubsteps)) return std::max(min_substeps, kMaxStableSubsteps);  // NaN too
  return std::max(min_substeps, static_cast<int>(need));
}

// Whether θ's fastest rate needs no more than kMaxStableSubsteps RK4 steps
// per interval dt (false for a NaN rate too).
inline bool ResolvableRate(const HullParams& p, const Eigen::Vector3d& max_speed, double dt) {
  return dt * FastestRate(p, max_speed) <= kMaxStableSubsteps;
}

// The model integrated over one sample interval [t_k, t_k+1) with τ held.
template <typename T>
Vec6<T> StepVessel(const HullParamsT<T>& p, const Vec6<T>& x, const Vec3<T>& tau, double dt,
                   int substeps) {
  const double h = dt / substeps;
  const auto f = [&](double, const Vec6<T>& xs) -> Vec6<T> {
    return VesselDerivative<T>(p, xs, tau);
  };
  Vec6<T> out = x;
  for (int i = 0; i < substeps; ++i) out = Rk4Step(f, 0.0, out, h);
  return out;
}

// θ index i < kLogParams is stored as its log in the θ block.
inline constexpr int kLogParams = 3;
template <typename T>
HullParamsT<T> HullFromBlock(const T* q) {
  using std::exp;
  HullParamsT<T> p;
  for (int i = 0; i < HullParams::kSize; ++i) p[i] = i < kLogParams ? T(exp(q[i])) : q[i];
  return p;
}
inline double BlockValue(int i, double theta) { return i < kLogParams ? std::log(theta) : theta; }

// kBias: a bias block b (3) follows the θ block q (9). kGain: the log input
// gain log g (3) follows. kNext: the next segment's initial state (6)
// follows s_j (6). Parameter blocks, in order: q, [b], [log g], s_j, [s_j+1].
template <bool kBias, bool kNext, bool kGain = false>
class ShootingResidual {
 public:
  explicit ShootingResidual(const ShootingSegment& seg) : seg_(seg) {}

  // Block indices.
  static constexpr int kBiasBlock = kBias ? 1 : -1;
  static constexpr int kGainBlock = kGain ? 1 + kBias : -1;
  static constexpr int kS0Block = 1 + kBias + kGain;
  static constexpr int kS1Block = kNext ? kS0Block + 1 : -1;
  static constexpr int kBlocks = kS0Block + 1 + kNext;

  // The blocks in the order above, then the residuals (Ceres' autodiff
  // functor signature for any of the block layouts).
  template <typename T, typename... Rest>
  bool operator()(const T* q, Rest... rest) const {
    static_assert(sizeof...(Rest) == kBlocks, "one pointer per block after q, then the residuals");
    const std::tuple<Rest...> a(rest...);
    const auto block = [&](auto index) -> const T* {
      constexpr int i = decltype(index)::value;
      if constexpr (i < 0)
        return nullptr;
      else
        return std::get<i - 1>(a);
    };
    return Evaluate(q, block(std::integral_constant<int, kBiasBlock>()),
                    block(std::integral_constant<int, kGainBlock>()),
                    block(std::integral_constant<int, kS0Block>()),
                    block(std::integral_constant<int, kS1Block>()), std::get<kBlocks - 1>(a));
  }

  const ShootingSegment& segment() const { return seg_; }

  // The residuals and, where `jacobians[i]` is not null, their Jacobian
  // with respect to block i (row-major, residuals × block size), in the
  // layout of a ceres::CostFunction: the analytic counterpart of autodiff
  // through operator() (shooting_sensitivity.h), with the same residuals.
  bool EvaluateWithJacobians(const double* const* blocks, double* residual,
                             double** jacobians) const {
    const double* bias = kBias ? blocks[kBiasBlock] : nullptr;
    const double* gain = kGain ? blocks[kGainBlock] : nullptr;
    const double* s1 = kNext ? blocks[kS1Block] : nullptr;
    if (jacobians == nullptr)
      return Evaluate(blocks[0], bias, gain, blocks[kS0Block], s1, residual);
    return EvaluateSensitivity(blocks[0], bias, gain, blocks[kS0Block], s1, residual, jacobians);
  }

 private:
  // |u| + |v| + |r| beyond which a trial run has diverged [m/s, rad/s].
  static constexpr double kDivergedSpeed = 1e6;

  template <typename T>
  static double ValueOf(const T& x) {
    if constexpr (std::is_same_v<T, double>)
      return x;
    else
      return x.a;  // ceres::Jet
  }

  template <typename T>
  static T Robust(const T& r, IdentLoss loss, double delta) {
    using std::abs;
    using std::log;
    using std::sqrt;
    switch (loss) {
      case IdentLoss::kNone:
        return r;
      case IdentLoss::kHuber: {
        // ρ(s) = s for s ≤ δ², 2δ√s − δ² beyond.
        const T a = abs(r);
        if (a <= T(delta)) return r;
        const T m = sqrt(T(2.0 * delta) * a - T(delta * delta));
        return r < T(0) ? T(-m) : m;
      }
      case IdentLoss::kCauchy: {
        // ρ(s) = δ² log(1 + s/δ²).
        const T m = T(delta) * sqrt(log(T(1) + r * r / T(delta * delta)));
        return r < T(0) ? T(-m) : m;
      }
    }
    return r;
  }

  // dRobust/dr at r, for the chain rule of EvaluateSensitivity.
  static double RobustSlope(double r, double robust, IdentLoss loss, double delta) {
    const double a = std::abs(r), m = std::abs(robust);
    switch (loss) {
      case IdentLoss::kNone:
        return 1.0;
      case IdentLoss::kHuber:
        return a <= delta ? 1.0 : delta / m;
      case IdentLoss::kCauchy:
        // d/da δ√log(1 + a²/δ²) = a / (m (1 + a²/δ²)), → 1 as a → 0.
        return m > 0 ? a / (m * (1.0 + a * a / (delta * delta))) : 1.0;
    }
    return 1.0;
  }

  // Evaluate<double> with the forward sensitivity S = ∂x/∂(q, b, log g, s0)
  // carried along, and each residual row a multiple of a row of S.
  bool EvaluateSensitivity(const double* q, const double* bias, const double* log_gain,
                           const double* s0, const double* s1, double* residual,
                           double** jac) const {
    using L = SensitivityLayout<kBias, kGain>;
    constexpr int P = HullParams::kSize;
    constexpr int kS0 = kS0Block;
    const IdentificationLog& log = *seg_.log;
    const ShootingWeights& wt = *seg_.weights;
    const HullParams p = HullFromBlock(q);
    Vec6d x = Eigen::Map<const Vec6d>(s0);
    typename L::Matrix S = L::Matrix::Zero();
    for (int i = 0; i < 6; ++i) S(i, L::kState + i) = 1.0;
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    if constexpr (kBias) b = Eigen::Map<const Eigen::Vector3d>(bias);
    if (!ResolvableRate(p, seg_.max_speed, seg_.max_dt)) return false;
    Eigen::Vector3d g = Eigen::Vector3d::Ones();
    if constexpr (kGain) g = Eigen::Map<const Eigen::Vector3d>(log_gain).array().exp();
    const int n_sub = StableSubsteps(p, seg_.max_speed, seg_.max_dt, seg_.substeps);
    // Row `row` of the Jacobian: `w` times row `c` of S; −w e_c on s1.
    const auto write = [&](int row, int c, double w, bool continuity) {
      if (jac[0])
        for (int j = 0; j < P; ++j) jac[0][row * P + j] = w * S(c, L::kTheta + j);
      if constexpr (kBias)
        if (jac[1])
          for (int j = 0; j < 3; ++j) jac[1][row * 3 + j] = w * S(c, L::kBiasCol + j);
      if constexpr (kGain)
        if (jac[kGainBlock])
          for (int j = 0; j < 3; ++j) jac[kGainBlock][row * 3 + j] = w * S(c, L::kGainCol + j);
      if (jac[kS0])
        for (int j = 0; j < 6; ++j) jac[kS0][row * 6 + j] = w * S(c, L::kState + j);
      if constexpr (kNext)
        if (jac[kS0 + 1])
          for (int j = 0; j < 6; ++j) jac[kS0 + 1][row * 6 + j] = continuity && j == c ? -w : 0.0;
    };
    int r = 0;
    for (std::size_t k = seg_.i0;; ++k) {
      if (k < seg_.i1 || !seg_.has_next) {
        const Vec6d& z = log.z[k];
        for (int c = 0; c < kIdentChannels; ++c)
          if (seg_.used[c]) {
            const double e = (x[c] - z[c]) * wt.inv_sigma[c];
            residual[r] = Robust(e, wt.loss, wt.loss_scale);
            write(r, c, RobustSlope(e, residual[r], wt.loss, wt.loss_scale) * wt.inv_sigma[c],
                  false);
            ++r;
          }
      }
      if (k == seg_.i1) break;
      if (!(std::abs(x[3]) + std::abs(x[4]) + std::abs(x[5]) < kDivergedSpeed)) return false;
      const Eigen::Vector3d gained = g.cwiseProduct(log.tau_b[k]);
      StepVesselWithSensitivity<kBias, kGain>(p, Eigen::Vector3d(gained + b), gained,
                                              log.t[k + 1] - log.t[k], n_sub, &x, &S);
    }
    if constexpr (kNext)
      for (int i = 0; i < 6; ++i) {
        residual[r] = (x[i] - s1[i]) * wt.inv_continuity[i];
        write(r, i, wt.inv_continuity[i], true);
        ++r;
      }
    for (int i = 0; i < r; ++i)
      if (!std::isfinite(residual[i])) return false;
    if (!S.allFinite()) return false;
    return true;
  }

  template <typename T>
  bool Evaluate(const T* q, const T* bias, const T* log_gain, const T* s0, const T* s1,
                T* residual) const {
    const IdentificationLog& log = *seg_.log;
    const ShootingWeights& w = *seg_.weights;
    const HullParamsT<T> p = HullFromBlock(q);
    Vec6<T> x;
    for (int i = 0; i < 6; ++i) x[i] = s0[i];
    Vec3<T> b = Vec3<T>::Zero();
    if constexpr (kBias)
      for (int i = 0; i < 3; ++i) b[i] = bias[i];
    Vec3<T> g = Vec3<T>::Ones();
    if constexpr (kGain) {
      using std::exp;
      for (int i = 0; i < 3; ++i) g[i] = exp(log_gain[i]);
    }
    HullParams pv;
    for (int i = 0; i < HullParams::kSize; ++i) pv[i] = ValueOf(p[i]);
    if (!ResolvableRate(pv, seg_.max_speed, seg_.max_dt)) return false;
    const int n_sub = StableSubsteps(pv, seg_.max_speed, seg_.max_dt, seg_.substeps);
    int r = 0;
    for (std::size_t k = seg_.i0;; ++k) {
      if (k < seg_.i1 || !seg_.has_next) {
        const Vec6d& z = log.z[k];
        for (int c = 0; c < kIdentChannels; ++c)
          if (seg_.used[c])
            residual[r++] = Robust(T((x[c] - z[c]) * w.inv_sigma[c]), w.loss, w.loss_scale);
      }
      if (k == seg_.i1) break;
      if (!(std::abs(ValueOf(x[3])) + std::abs(ValueOf(x[4])) + std::abs(ValueOf(x[5])) <
            kDivergedSpeed))
        return false;
      const Vec3<T> tau = g.cwiseProduct(log.tau_b[k].template cast<T>()) + b;
      x = StepVessel<T>(p, x, tau, log.t[k + 1] - log.t[k], n_sub);
    }
    if constexpr (kNext)
      for (int i = 0; i < 6; ++i) residual[r++] = (x[i] - s1[i]) * w.inv_continuity[i];
    for (int i = 0; i < r; ++i)
      if (!std::isfinite(ValueOf(residual[i]))) return false;
    return true;
  }

  ShootingSegment seg_;
};

// The state trajectory over samples i0 … i1 from x0 (doubles), for
// residual statistics and the validation runs; the substeps as in the fit.
inline std::vector<Vec6d> SimulateSamples(
    const IdentificationLog& log, std::size_t i0, std::size_t i1, const HullParams& p,
    const Eigen::Vector3d& bias, const Vec6d& x0, int min_substeps,
    const Eigen::Vector3d& max_speed = Eigen::Vector3d::Zero(),
    const Eigen::Vector3d& gain = Eigen::Vector3d::Ones()) {
  double dt_max = 0.0;
  for (std::size_t k = i0; k < i1; ++k) dt_max = std::max(dt_max, log.t[k + 1] - log.t[k]);
  const int substeps = StableSubsteps(p, max_speed, dt_max, min_substeps);
  std::vector<Vec6d> out;
  out.reserve(i1 - i0 + 1);
  Vec6d x = x0;
  for (std::size_t k = i0;; ++k) {
    out.push_back(x);
    if (k == i1) break;
    x = StepVessel<double>(p, x, Eigen::Vector3d(gain.cwiseProduct(log.tau_b[k]) + bias),
                           log.t[k + 1] - log.t[k], substeps);
  }
  return out;
}

}  // namespace usvtune
