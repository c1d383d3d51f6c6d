#include "optimizers/identification/solver/hull_identifier.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "core/text/number_text.h"
#include "optimizers/identification/solver/input_gain_manifold.h"
#include "optimizers/identification/solver/shooting_cost.h"

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile
constexpr double kMaxCell = 1e150;          // largest |log value| whose square sums stay finite
constexpr std::string_view kTauNames[3] = {"tau_x", "tau_y", "tau_n"};
constexpr double kNoiseFloorRelative = 1e-9;  // σ̂ floor / channel RMS (equations.md §13.5)

// Where a log is cut: the estimation part is samples 0 … est_end, the
// hold-out est_end … n − 1; segments start at starts[j] and the last one
// ends at est_end (it absorbs the remainder, so it is 1 to 2 segments long).
struct LogPlan {
  std::size_t est_end = 0;
  std::vector<std::size_t> starts;
  std::array<bool, kIdentChannels> used{};
  std::array<bool, 6> held{};  // initial-state components nothing observes
  // The largest smoothed |u|, |v|, |r| of the log, for StableSubsteps.
  Eigen::Vector3d max_speed = Eigen::Vector3d::Zero();
};

double MeanPeriod(const IdentificationLog& log) {
  return (log.t.back() - log.t.front()) / double(log.size() - 1);
}

void ValidateLogs(const std::vector<IdentificationLog>& logs, const HullIdentifierOptions& o) {
  if (logs.empty()) throw std::invalid_argument("IdentifyHull: no log given");
  for (const IdentificationLog& log : logs) {
    const std::string& name = log.name;
    if (log.tau_b.size() != log.size() || log.z.size() != log.size())
      throw std::invalid_argument(name + ": t has " + std::to_string(log.size()) +
                                  " samples but tau has " + std::to_string(log.tau_b.size()) +
                                  " and the channels " + std::to_string(log.z.size()));
    if (log.size() < 3) throw std::invalid_argument(name + ": fewer than 3 samples");
    for (std::size_t k = 1; k < log.size(); ++k)
      if (!(log.t[k] > log.t[k - 1]))
        throw std::invalid_argument(name + ": t is not strictly increasing at sample " +
                                    std::to_string(k));
    if (!log.has_positions() && !log.has_velocities())
      throw std::invalid_argument(name + ": needs all of x, y, psi or all of u, v, r (or both)");
    bool any = false;
    for (int c = 0; c < kIdentChannels; ++c) any |= log.measured[c] && o.use[c];
    if (!any) throw std::invalid_argument(name + ": none of the channels to fit is in the log");
    const std::size_t need = o.MinimumSamples(MeanPeriod(log));
    if (log.size() < need)
      throw std::invalid_argument(
          name + ": " + std::to_string(log.size()) + " samples (Ts = " + Num(MeanPeriod(log)) +
          " s) are too few for one segment_length_s = " + Num(o.segment_length_s) +
          " s segment plus a holdout_fraction = " + Num(o.holdout_fraction) + " hold-out; " +
          (need == kUnreachableSamples ? std::string("no log can be that long")
                                       : "at least " + std::to_string(need) + " needed"));
    // The fit squares (x̂ − z)/σ and sums it over the log: a cell beyond
    // 1e150 overflows that to inf, and Ceres then fails on a garbage θ.
    const auto check = [&](double v, std::size_t k, std::string_view what) {
      if (!(std::abs(v) <= kMaxCell))
        throw std::invalid_argument(
            name + ": sample " + std::to_string(k) + " (t = " + Num(log.t[k]) +
            "): " + std::string(what) + " = " + Num(v) +
            (std::isfinite(v) ? " is too large (|value| must be <= " + Num(kMaxCell) + ")"
                              : " is not finite"));
    };
    for (std::size_t k = 0; k < log.size(); ++k) {
      check(log.t[k], k, "t");
      for (int i = 0; i < 3; ++i) check(log.tau_b[k][i], k, kTauNames[i]);
      for (int c = 0; c < kIdentChannels; ++c)
        if (log.measured[c]) check(log.z[k][c], k, kIdentChannelNames[c]);
    }
  }
}

LogPlan PlanLog(const IdentificationLog& log, const HullIdentifierOptions& o) {
  LogPlan plan;
  const std::size_t n = log.size();
  plan.est_end = EstimationEnd(n, o.holdout_fraction);
  const std::size_t steps = SegmentSteps(o.segment_length_s, MeanPeriod(log));
  const std::size_t count = std::max<std::size_t>(1, plan.est_end / steps);
  for (std::size_t j = 0; j < count; ++j) plan.starts.push_back(j * steps);
  for (int c = 0; c < kIdentChannels; ++c) plan.used[c] = log.measured[c] && o.use[c];
  // x and y enter nothing else; ψ only the positions.
  plan.held[0] = !plan.used[0];
  plan.held[1] = !plan.used[1];
  plan.held[2] = !plan.used[0] && !plan.used[1] && !plan.used[2];
  return plan;
}

// Noise std from the second difference: for white noise e, Δ²e has
// variance 6σ², and at a fast sampling the signal's Δ² is small. Only the
// start of the first fit; the residuals replace it.
std::array<double, kIdentChannels> DifferenceNoiseStd(const std::vector<IdentificationLog>& logs,
                                                      const std::vector<LogPlan>& plans) {
  std::array<double, kIdentChannels> ss{}, cnt{}, scale{};
  for (std::size_t l = 0; l < logs.size(); ++l)
    for (int c = 0; c < kIdentChannels; ++c) {
      if (!plans[l].used[c]) continue;
      for (std::size_t k = 1; k + 1 <= plans[l].est_end; ++k) {
        const double d = logs[l].z[k + 1][c] - 2 * logs[l].z[k][c] + logs[l].z[k - 1][c];
        ss[c] += d * d;
        cnt[c] += 1;
        scale[c] = std::max(scale[c], std::abs(logs[l].z[k][c]));
      }
    }
  std::array<double, kIdentChannels> out{};
  for (int c = 0; c < kIdentChannels; ++c)
    out[c] = cnt[c] > 0 ? std::max(std::sqrt(ss[c] / (6 * cnt[c])), 1e-9 * std::max(scale[c], 1e-3))
                        : 1.0;
  return out;
}

struct SegmentRef {
  std::size_t log = 0, first = 0, last = 0;
  bool has_next = false;
  double* state = nullptr;
};

// The multiple-shooting problem and its storage.
class ShootingProblem {
 public:
  ShootingProblem(const std::vector<IdentificationLog>& logs, const std::vector<LogPlan>& plans,
                  const std::vector<SmoothedLog>& smoothed, const HullParams& start,
                  const HullIdentifierOptions& o)
      : logs_(logs), plans_(plans), o_(o) {
    set_theta(start);
    std::size_t total = 0;
    for (const LogPlan& p : plans) total += p.starts.size();
    states_.resize(6 * total);  // no reallocation after blocks point into it
    std::size_t s = 0;
    for (std::size_t l = 0; l < logs.size(); ++l) {
      const LogPlan& plan = plans[l];
      for (std::size_t j = 0; j < plan.starts.size(); ++j, ++s) {
        SegmentRef ref;
        ref.log = l;
        ref.first = plan.starts[j];
        ref.has_next = j + 1 < plan.starts.size();
        ref.last = ref.has_next ? plan.starts[j + 1] : plan.est_end;
        ref.state = &states_[6 * s];
        const Vec6d& x0 = smoothed[l].x[ref.first];
        for (int i = 0; i < 6; ++i) ref.state[i] = x0[i];
        segments_.push_back(ref);
      }
    }
    weights_.loss = o.loss;
    weights_.loss_scale = o.loss_scale;
    SetNoiseFloor();
    Build();
  }

  ceres::Problem& problem() { return problem_; }
  double* theta_block() { return q_.data(); }
  double* bias() { return bias_.data(); }
  double* log_gain() { return log_gain_.data(); }
  const double* log_gain() const { return log_gain_.data(); }
  // g = exp(log g) per DOF; 1 without a gain block.
  Eigen::Vector3d gain_vector() const {
    return Eigen::Vector3d(log_gain_[0], log_gain_[1], log_gain_[2]).array().exp();
  }
  ShootingWeights& weights() { return weights_; }
  const std::vector<SegmentRef>& segments() const { return segments_; }
  long free_parameters() const { return free_parameters_; }
  const std::array<double, kIdentChannels>& noise_floor() const { return noise_floor_; }

  HullParams theta() const {
    HullParams p;
    p = HullFromBlock(q_.data());
    return p;
  }
  void set_theta(const HullParams& p) {
    for (int i = 0; i < P; ++i) q_[i] = BlockValue(i, p[i]);
  }
  Eigen::Vector3d bias_vector() const { return Eigen::Vector3d(bias_[0], bias_[1], bias_[2]); }
  void set_bias(const Eigen::Vector3d& b) {
    for (int i = 0; i < 3; ++i) bias_[i] = b[i];
  }

  // The measurement residuals: samples times fitted channels, over every
  // segment (the N of the degrees-of-freedom factor).
  long measurements() const {
    long n = 0;
    for (const SegmentRef& s : segments_) {
      int nc = 0;
      for (bool u : plans_[s.log].used) nc += u;
      n += static_cast<long>(s.last - s.first + (s.has_next ? 0 : 1)) * nc;
    }
    return n;
  }

  // Σ e² and counts per channel of the unweighted measurement residuals;
  // with `abs`, also every |e| (for a median).
  void ResidualSums(std::array<double, kIdentChannels>* ss,
                    std::array<double, kIdentChannels>* count,
                    std::array<std::vector<double>, kIdentChannels>* abs = nullptr) const {
    ss->fill(0.0);
    count->fill(0.0);
    const HullParams p = theta();
    for (const SegmentRef& s : segments_) {
      const IdentificationLog& log = logs_[s.log];
      Vec6d x0;
      for (int i = 0; i < 6; ++i) x0[i] = s.state[i];
      const std::vector<Vec6d> x =
          SimulateSamples(log, s.first, s.last, p, bias_vector(), x0, o_.substeps,
                          plans_[s.log].max_speed, gain_vector());
      const std::size_t m = s.last - s.first + (s.has_next ? 0 : 1);
      for (std::size_t k = 0; k < m; ++k)
        for (int c = 0; c < kIdentChannels; ++c)
          if (plans_[s.log].used[c]) {
            const double e = x[k][c] - log.z[s.first + k][c];
            (*ss)[c] += e * e;
            (*count)[c] += 1;
            if (abs) (*abs)[c].push_back(std::abs(e));
          }
    }
  }

  // Per used channel, the RMS RK4 error of the segments' free runs at the
  // current θ (equations.md §13.5): the run at the fit's step against one
  // at half of it, × 16/15 (RK4's global error falls 16-fold per halving,
  // so that difference is 15/16 of the full step's error). NaN if unused.
  std::array<double, kIdentChannels> DiscretizationStd() const {
    std::array<double, kIdentChannels> ss{}, cnt{}, out{};
    const HullParams p = theta();
    for (const SegmentRef& s : segments_) {
      const IdentificationLog& log = logs_[s.log];
      const Eigen::Vector3d& speed = plans_[s.log].max_speed;
      const Vec6d x0 = Eigen::Map<const Vec6d>(s.state);
      double dt_max = 0.0;
      for (std::size_t k = s.first; k < s.last; ++k)
        dt_max = std::max(dt_max, log.t[k + 1] - log.t[k]);
      const int n = StableSubsteps(p, speed, dt_max, o_.substeps);
      const std::vector<Vec6d> full =
          SimulateSamples(log, s.first, s.last, p, bias_vector(), x0, n, speed, gain_vector());
      const std::vector<Vec6d> half =
          SimulateSamples(log, s.first, s.last, p, bias_vector(), x0, 2 * n, speed, gain_vector());
      for (std::size_t k = 0; k < full.size(); ++k)
        for (int c = 0; c < kIdentChannels; ++c)
          if (plans_[s.log].used[c]) {
            const double e = (16.0 / 15.0) * (full[k][c] - half[k][c]);
            ss[c] += e * e;
            cnt[c] += 1;
          }
    }
    for (int c = 0; c < kIdentChannels; ++c) out[c] = cnt[c] > 0 ? std::sqrt(ss[c] / cnt[c]) : kNaN;
    return out;
  }

  // σ per channel → measurement and continuity weights (equations.md §13: continuity
  // as if its σ were `continuity_std_ratio` of the channel's). A state
  // component without a measured channel borrows the smallest σ of its
  // group (positions or velocities), or else of the other group.
  void SetNoiseStd(const std::array<double, kIdentChannels>& sigma,
                   const std::array<bool, kIdentChannels>& used_any) {
    double group_min[2] = {kNaN, kNaN};
    for (int c = 0; c < kIdentChannels; ++c) {
      weights_.inv_sigma[c] = used_any[c] ? 1.0 / sigma[c] : 0.0;
      if (used_any[c]) {
        double& g = group_min[c / 3];
        g = std::isnan(g) ? sigma[c] : std::min(g, sigma[c]);
      }
    }
    for (int i = 0; i < 6; ++i) {
      double s = used_any[i] ? sigma[i] : group_min[i / 3];
      if (std::isnan(s)) s = group_min[1 - i / 3];
      weights_.inv_continuity[i] = 1.0 / (o_.continuity_std_ratio * s);
    }
  }

 private:
  void Build() {
    for (const SegmentRef& s : segments_) AddSegment(s);
    HoldFixedParameters();
  }

  // One segment's residuals: over θ, b (when estimated), its own initial
  // state and, for continuity, the next segment's.
  void AddSegment(const SegmentRef& s) {
    ShootingSegment seg;
    seg.log = &logs_[s.log];
    seg.i0 = s.first;
    seg.i1 = s.last;
    seg.has_next = s.has_next;
    seg.substeps = o_.substeps;
    seg.max_speed = plans_[s.log].max_speed;
    for (std::size_t k = s.first; k < s.last; ++k)
      seg.max_dt = std::max(seg.max_dt, seg.log->t[k + 1] - seg.log->t[k]);
    seg.used = plans_[s.log].used;
    seg.weights = &weights_;
    std::vector<double*> blocks = {q_.data()};
    if (o_.estimate_bias) blocks.push_back(bias_.data());
    const bool gain = o_.input_gain.identified();
    if (gain) blocks.push_back(log_gain_.data());
    blocks.push_back(s.state);
    if (s.has_next) blocks.push_back((&s + 1)->state);
    problem_.AddResidualBlock(MakeShootingCost(seg, o_.estimate_bias, gain), nullptr, blocks);
  }

  // Fixed parameters and held states: a subset manifold (or a constant
  // block); what remains free is counted for the degrees of freedom.
  void HoldFixedParameters() {
    std::array<bool, P> fixed{};
    for (int i = 0; i < P; ++i) fixed[i] = o_.fixed[i].has_value();
    const int held = Hold(fixed);
    SetBounds();
    free_parameters_ = P - held + (o_.estimate_bias ? 3 : 0);
    // log g on the span of the gain directions (input_gain.h); all three
    // free need no manifold.
    const auto& dirs = o_.input_gain.directions;
    if (dirs.cols() > 0 && dirs.cols() < 3)
      problem_.SetManifold(log_gain_.data(), new InputGainManifold(dirs));
    free_parameters_ += dirs.cols();
    for (const SegmentRef& s : segments_) {
      std::vector<int> held;
      for (int i = 0; i < 6; ++i)
        if (plans_[s.log].held[i]) held.push_back(i);
      if (!held.empty()) problem_.SetManifold(s.state, new ceres::SubsetManifold(6, held));
      free_parameters_ += 6 - static_cast<long>(held.size());
    }
  }

  // The box of equations.md §13.3 on the θ block: a mass's bounds as logs,
  // a damping coefficient ≥ 0 unless the options say otherwise.
  void SetBounds() {
    for (int i = 0; i < P; ++i) {
      if (o_.fixed[i]) continue;
      const std::optional<double> lo = i < kLogParams ? o_.lower[i] : o_.lower[i].value_or(0.0);
      if (lo && !(i < kLogParams && !(*lo > 0)))
        problem_.SetParameterLowerBound(q_.data(), i, BlockValue(i, *lo));
      if (o_.upper[i]) problem_.SetParameterUpperBound(q_.data(), i, BlockValue(i, *o_.upper[i]));
    }
  }

 public:
  // The θ block with `held` parameters held (the fixed ones, and for the
  // covariance those at a bound too); returns their number.
  int Hold(const std::array<bool, P>& held) {
    std::vector<int> idx;
    for (int i = 0; i < P; ++i)
      if (held[i]) idx.push_back(i);
    if (static_cast<int>(idx.size()) == P) {
      problem_.SetParameterBlockConstant(q_.data());
    } else {
      problem_.SetParameterBlockVariable(q_.data());
      problem_.SetManifold(q_.data(), idx.empty() ? nullptr : new ceres::SubsetManifold(P, idx));
    }
    return static_cast<int>(idx.size());
  }

  // Whether free parameter i ended on its lower or upper bound: Ceres
  // projects a step onto the box, so a parameter pressed against it sits
  // there to rounding.
  bool AtBound(int i) const {
    if (o_.fixed[i]) return false;
    const double q = q_[i];
    const double lo = problem_.GetParameterLowerBound(q_.data(), i);
    const double hi = problem_.GetParameterUpperBound(q_.data(), i);
    const double tol = 1e-9 * std::max({1.0, std::abs(lo) < 1e300 ? std::abs(lo) : 0.0,
                                        std::abs(hi) < 1e300 ? std::abs(hi) : 0.0});
    return q - lo <= tol || hi - q <= tol;
  }

 private:
  const std::vector<IdentificationLog>& logs_;
  const std::vector<LogPlan>& plans_;
  const HullIdentifierOptions& o_;
  std::array<double, P> q_{};
  std::array<double, 3> bias_{};
  std::array<double, 3> log_gain_{};  // log g: 0 is g = 1, the mapped input as logged
  std::vector<double> states_;
  std::vector<SegmentRef> segments_;
  ShootingWeights weights_;
  std::array<double, kIdentChannels> noise_floor_{};

  // The floor of an estimated σ (equations.md §13.5): kNoiseFloorRelative of
  // the channel's RMS over the estimation parts, at least 1e-12 in its
  // unit. Rounding in double is 1e-16 relative, and a 10⁴-step free run
  // loses at most a few digits more, so a residual below the floor is
  // rounding, not noise: σ stops there instead of going to 0 (which would
  // make the weights infinite).
  void SetNoiseFloor() {
    std::array<double, kIdentChannels> ss{}, cnt{};
    for (std::size_t l = 0; l < logs_.size(); ++l)
      for (int c = 0; c < kIdentChannels; ++c)
        if (plans_[l].used[c])
          for (std::size_t k = 0; k <= plans_[l].est_end; ++k) {
            ss[c] += logs_[l].z[k][c] * logs_[l].z[k][c];
            cnt[c] += 1;
          }
    for (int c = 0; c < kIdentChannels; ++c)
      noise_floor_[c] =
          std::max(kNoiseFloorRelative * (cnt[c] > 0 ? std::sqrt(ss[c] / cnt[c]) : 0.0), 1e-12);
  }
  ceres::Problem problem_;
  long free_parameters_ = 0;
};

// The columns of J that UndeterminedParameters examines: the free log θ,
// then b, named, with the unit of each column.
struct ParameterColumns {
  std::vector<std::string> names;
  std::vector<double> scale;
  std::vector<double*> blocks;
};

// `held`: the θ the problem holds (fixed, or at a bound); `ref`: the
// magnitude that puts a damping column (∂r/∂D) in the units of a log-mass
// column (∂r/∂log m), the change per relative change.
ParameterColumns FreeParameterColumns(ShootingProblem& sp, const HullIdentifierOptions& o,
                                      const std::array<bool, P>& held, const HullParams& ref,
                                      const Eigen::Vector3d& force_scale) {
  ParameterColumns cols;
  for (int i = 0; i < P; ++i)
    if (!held[i]) {
      cols.names.emplace_back(HullParams::kNames[i]);
      cols.scale.push_back(i < kLogParams ? 1.0 : std::max(std::abs(ref[i]), 1e-300));
    }
  if (!cols.names.empty()) cols.blocks.push_back(sp.theta_block());
  if (o.estimate_bias) {
    cols.blocks.push_back(sp.bias());
    const char* bias_names[3] = {"bias_x", "bias_y", "bias_n"};
    for (int i = 0; i < 3; ++i) {
      cols.names.emplace_back(bias_names[i]);
      cols.scale.push_back(force_scale[i]);
    }
  }
  // The gain's tangent columns (Ceres' Jacobian is in the manifold's
  // tangent space): changes of log g, relative like those of log m.
  if (o.input_gain.identified()) {
    cols.blocks.push_back(sp.log_gain());
    for (const std::string& n : o.input_gain.names) {
      cols.names.push_back(n);
      cols.scale.push_back(1.0);
    }
  }
  return cols;
}

// S = A − B C⁻¹ Bᵀ of H = JᵀJ, whose first q columns are the parameters
// and the rest the segment states; nullopt when C cannot be factored.
std::optional<Eigen::MatrixXd> ParameterInformation(const Eigen::SparseMatrix<double>& H, int q) {
  const int m = static_cast<int>(H.cols()) - q;
  Eigen::MatrixXd S = Eigen::MatrixXd(H.topLeftCorner(q, q));
  if (m == 0) return S;
  // States scaled to a unit diagonal (S does not depend on it), and a
  // ridge that keeps C factorable when a state is itself undetermined.
  Eigen::VectorXd d(m);
  for (int j = 0; j < m; ++j) {
    const double h = H.coeff(q + j, q + j);
    d[j] = h > 0 && std::isfinite(h) ? 1.0 / std::sqrt(h) : 0.0;
  }
  Eigen::SparseMatrix<double> C = d.asDiagonal() * H.bottomRightCorner(m, m) * d.asDiagonal();
  Eigen::SparseMatrix<double> ridge(m, m);
  ridge.setIdentity();
  C += 1e-12 * ridge;
  for (int j = 0; j < m; ++j)
    if (d[j] == 0.0) C.coeffRef(j, j) = 1.0;
  const Eigen::MatrixXd B = Eigen::MatrixXd(H.topRightCorner(q, m)) * d.asDiagonal();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(C);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  S -= B * ldlt.solve(Eigen::MatrixXd(B.transpose()));
  return S;
}

// Adds to `out` the live columns in the weak directions of S: a direction
// v with vᵀ S v below 1e-6 (a relative std above 1000) or below 1e-12 of
// the largest (numerically null); with none below, the weakest one unless
// `out` names a dead column already. False when S has no eigenvectors.
bool NameWeakDirections(const Eigen::MatrixXd& S, const std::vector<int>& live,
                        const ParameterColumns& cols, std::vector<std::string>* out) {
  const int k = static_cast<int>(live.size());
  Eigen::MatrixXd Sl(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      Sl(a, b) = 0.5 * (S(live[a], live[b]) + S(live[b], live[a])) * cols.scale[live[a]] *
                 cols.scale[live[b]];
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Sl);
  if (es.info() != Eigen::Success) return false;
  const Eigen::VectorXd& lambda = es.eigenvalues();  // ascending
  const double tol = std::max(1e-6, 1e-12 * lambda[k - 1]);
  std::vector<bool> named(k, false);
  for (int e = 0; e < k; ++e) {
    if (!(lambda[e] <= tol) && (e > 0 || !out->empty())) break;
    // A unit vector: a component of 0.2 carries 4 % of the direction.
    for (int a = 0; a < k; ++a) named[a] = named[a] || std::abs(es.eigenvectors()(a, e)) >= 0.2;
  }
  for (int a = 0; a < k; ++a)
    if (named[a]) out->push_back(cols.names[live[a]]);
  return true;
}

// The free θ and bias components the logs do not determine. The columns
// of J for log θ are already comparable: the change of the residuals in σ
// units per relative change of θ; the bias columns are put in units of the
// logged force's RMS (`force_scale`). The segment states s are eliminated
// from JᵀJ: S = A − B C⁻¹ Bᵀ is the information on the parameters left once
// every state is fitted (and does not depend on the states' units); its
// weak directions name the parameters (NameWeakDirections). Called when
// the covariance has failed, so such a direction does exist: with none
// below the tolerance, the weakest one is taken.
std::vector<std::string> UndeterminedParameters(ShootingProblem& sp, const HullIdentifierOptions& o,
                                                const std::array<bool, P>& held,
                                                const HullParams& ref,
                                                const Eigen::Vector3d& force_scale) {
  ParameterColumns cols = FreeParameterColumns(sp, o, held, ref, force_scale);
  const int q = static_cast<int>(cols.names.size());
  if (q == 0) return {};
  for (const SegmentRef& s : sp.segments()) cols.blocks.push_back(s.state);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = cols.blocks;
  eo.num_threads = o.threads;
  ceres::CRSMatrix crs;
  if (!sp.problem().Evaluate(eo, nullptr, nullptr, nullptr, &crs)) return cols.names;
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>> J(
      crs.num_rows, crs.num_cols, static_cast<int>(crs.values.size()), crs.rows.data(),
      crs.cols.data(), crs.values.data());
  const Eigen::SparseMatrix<double> H = Eigen::SparseMatrix<double>(J.transpose()) * J;
  std::vector<std::string> out;
  std::vector<int> live;  // parameter columns that move some residual
  for (int j = 0; j < q; ++j) {
    if (H.coeff(j, j) > 0 && std::isfinite(H.coeff(j, j)))
      live.push_back(j);
    else
      out.push_back(cols.names[j]);
  }
  if (!live.empty()) {
    const std::optional<Eigen::MatrixXd> S = ParameterInformation(H, q);
    if (!S || !NameWeakDirections(*S, live, cols, &out)) return cols.names;
  }
  // In θ order.
  std::vector<std::string> sorted;
  for (const std::string& nm : cols.names)
    if (std::find(out.begin(), out.end(), nm) != out.end()) sorted.push_back(nm);
  return sorted;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : ", ") + v[i];
  return s;
}

// ---- The steps of IdentifyHull (hull_identifier.h, equations.md §13) ----

void Validate(const std::vector<IdentificationLog>& logs, const HullIdentifierOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("HullIdentifierOptions: " + why);
  ValidateLogs(logs, o);
}

std::vector<LogPlan> PlanLogs(const std::vector<IdentificationLog>& logs,
                              const HullIdentifierOptions& o) {
  std::vector<LogPlan> plans;
  for (const IdentificationLog& log : logs) plans.push_back(PlanLog(log, o));
  return plans;
}

// A channel is fitted when some log has it.
std::array<bool, kIdentChannels> UsedChannels(const std::vector<LogPlan>& plans) {
  std::array<bool, kIdentChannels> used{};
  for (const LogPlan& p : plans)
    for (int c = 0; c < kIdentChannels; ++c) used[c] = used[c] || p.used[c];
  return used;
}

std::vector<SmoothedLog> SmoothLogs(const std::vector<IdentificationLog>& logs,
                                    const HullIdentifierOptions& o) {
  std::vector<SmoothedLog> smoothed;
  for (const IdentificationLog& log : logs) smoothed.push_back(SmoothLog(log, o.smoothing));
  return smoothed;
}

// 1. The equation-error estimate over each log's estimation part only, so
// that the hold-out stays unseen by the fit.
EquationErrorResult EquationErrorStart(const std::vector<IdentificationLog>& logs,
                                       const std::vector<SmoothedLog>& smoothed,
                                       const std::vector<LogPlan>& plans,
                                       const HullIdentifierOptions& o) {
  std::vector<std::size_t> ends;
  for (const LogPlan& plan : plans) ends.push_back(plan.est_end + 1);
  return EquationErrorEstimate(logs, smoothed, ends, o.fixed, o.estimate_bias);
}

// The start of the fit: `fixed`, else `initial`, else the equation-error
// value. A non-positive equation-error value has no log θ: the start is
// EquationErrorEstimate's replacement, with a warning.
HullParams StartingTheta(const EquationErrorResult& ee, const HullIdentifierOptions& o,
                         HullIdentificationResult* res) {
  HullParams start = ee.theta;
  for (int i = 0; i < P; ++i) {
    if (o.initial[i]) start[i] = *o.initial[i];
    if (o.fixed[i]) start[i] = *o.fixed[i];
    res->fixed[i] = o.fixed[i].has_value();
    if (!o.initial[i] && !o.fixed[i] && !(ee.raw[i] > 0))
      res->warnings.push_back(std::string(HullParams::kNames[i]) +
                              ": the equation-error start was " + Num(ee.raw[i]) +
                              " (not positive); started from " + Num(start[i]) + " instead");
  }
  constexpr const char* kDof[3] = {"surge", "sway", "yaw"};
  for (int i = 0; i < 3; ++i)
    if (ee.floored[i] && !o.initial[i])
      res->warnings.push_back(
          std::string(kDof[i]) + ": the equation-error start had a time constant below " +
          Num(kMinTimeConstantSamples) +
          " sample intervals; started from the floor instead (m = " + Num(start[i]) + ")");
  return start;
}

// The σ of the first fit: the given ones, else the second-difference
// estimate, which the residuals of that fit then replace.
std::array<double, kIdentChannels> FirstNoiseStd(const std::vector<IdentificationLog>& logs,
                                                 const std::vector<LogPlan>& plans,
                                                 const HullIdentifierOptions& o,
                                                 HullIdentificationResult* res) {
  std::array<double, kIdentChannels> sigma = DifferenceNoiseStd(logs, plans);
  for (int c = 0; c < kIdentChannels; ++c) {
    res->noise_estimated[c] = res->used[c] && !o.noise_std[c];
    if (o.noise_std[c]) sigma[c] = *o.noise_std[c];
  }
  return sigma;
}

// The largest |u|, |v|, |r| of each smoothed log.
void SetMaxSpeeds(const std::vector<SmoothedLog>& smoothed, std::vector<LogPlan>* plans) {
  for (std::size_t l = 0; l < smoothed.size(); ++l) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const Vec6d& x : smoothed[l].x) m = m.cwiseMax(x.tail<3>().cwiseAbs());
    (*plans)[l].max_speed = m;
  }
}

// The total cost at the current θ, b and states; NaN when some segment
// cannot be evaluated.
double CurrentCost(ShootingProblem* sp, const HullIdentifierOptions& o) {
  ceres::Problem::EvaluateOptions eo;
  eo.num_threads = o.threads;
  double cost = kNaN;
  if (!sp->problem().Evaluate(eo, &cost, nullptr, nullptr, nullptr)) return kNaN;
  return std::isfinite(cost) ? cost : kNaN;
}

// The fallback of equations.md §13.2: when the cost at the start is not
// finite, a coarse scan over the free masses scaled by 2^k (k = 1 … 6, a
// heavier hull is slower and so integrates further) and, failing that, the
// damping scaled by 2^−k; the first finite one is the start. False, with
// the start left as it was, when none is.
bool FindFiniteStart(ShootingProblem* sp, const HullIdentifierOptions& o,
                     HullIdentificationResult* res) {
  if (std::isfinite(CurrentCost(sp, o))) return true;
  const HullParams start = sp->theta();
  for (int group = 0; group < 2; ++group)
    for (int k = 1; k <= 6; ++k) {
      HullParams trial = start;
      for (int i = 0; i < P; ++i)
        if (!o.fixed[i] && (group == 0 ? i < 3 : i >= 3))
          trial[i] *= std::pow(2.0, group == 0 ? k : -k);
      sp->set_theta(trial);
      if (std::isfinite(CurrentCost(sp, o))) {
        res->warnings.push_back(std::string("the cost at the equation-error start is not finite; "
                                            "started instead with the ") +
                                (group == 0 ? "masses" : "damping") + " scaled by " +
                                Num(std::pow(2.0, group == 0 ? k : -k)));
        return true;
      }
    }
  sp->set_theta(start);
  return false;
}

ceres::Solver::Options SolverOptions(const HullIdentifierOptions& o) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.num_threads = o.threads;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

// 4. σ̂ from the residuals, unbiased for the whole problem: Σ e² / (n_c (1 −
// p / N)). With a robust loss the scale must be robust too, or the outliers
// it is meant to discount would inflate σ̂ and hide themselves: 1.4826 ·
// median |e| (the normal-consistent MAD), with the same degrees-of-freedom
// factor.
void ReestimateNoiseStd(const ShootingProblem& sp, const HullIdentifierOptions& o,
                        const std::array<bool, kIdentChannels>& estimated,
                        std::array<double, kIdentChannels>* sigma) {
  std::array<double, kIdentChannels> ss, cnt;
  std::array<std::vector<double>, kIdentChannels> abs;
  const bool robust = o.loss != IdentLoss::kNone;
  sp.ResidualSums(&ss, &cnt, robust ? &abs : nullptr);
  const double dof = std::max(0.1, 1.0 - double(sp.free_parameters()) / double(sp.measurements()));
  for (int c = 0; c < kIdentChannels; ++c)
    if (estimated[c] && cnt[c] > 0) {
      const double floor = sp.noise_floor()[c];
      double var = ss[c] / cnt[c];
      if (robust) {
        std::vector<double>& a = abs[c];
        std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
        const double mad = 1.482602218505602 * a[a.size() / 2];
        var = mad * mad;
      }
      (*sigma)[c] = std::max(std::sqrt(var / dof), floor);
    }
}

// Whether the residuals are at the RK4 discretization error δ of the
// fitted free runs (equations.md §13.5): the mean of (δ_c / σ̂_c)² over the
// estimated channels is at least 1 / kExactFitDiscretization². On a log
// without noise the cost at the truth is about Σ_c n_c (δ_c/σ̂_c)², and the
// fit's, by σ̂'s definition (13.5), Σ_c n_c (1 − p/N) below it, so the mean
// is about 1 or more (the fit trades the channels against one another, so
// one channel alone may sit well above its δ); with noise it is (δ/σ)².
bool AtDiscretizationLevel(const std::array<bool, kIdentChannels>& estimated,
                           const std::array<double, kIdentChannels>& sigma,
                           const std::array<double, kIdentChannels>& discretization) {
  double sum = 0.0;
  int n = 0;
  for (int c = 0; c < kIdentChannels; ++c)
    if (estimated[c]) {
      const double ratio = discretization[c] / sigma[c];
      sum += std::isfinite(ratio) ? ratio * ratio : 0.0;
      ++n;
    }
  return n > 0 && sum / n >= 1.0 / (kExactFitDiscretization * kExactFitDiscretization);
}

// Whether every estimated σ is at its floor: the model reproduces the log
// to rounding (equations.md §13.5).
bool AtNoiseFloor(const ShootingProblem& sp, const std::array<bool, kIdentChannels>& estimated,
                  const std::array<double, kIdentChannels>& sigma) {
  bool any = false;
  for (int c = 0; c < kIdentChannels; ++c)
    if (estimated[c]) {
      any = true;
      if (sigma[c] > sp.noise_floor()[c]) return false;
    }
  return any;
}

// ---- Bounds as an active set (equations.md §13.3) ----
//
// Ceres projects every step onto the box. A damping coefficient whose
// optimum is on its bound (a hull without quadratic damping: Xuu = 0) is
// pushed against it by every step; the projection cuts that component, so
// the quadratic model promises a decrease the projected step never gives,
// the step ratio sits near 0.25 or below, the trust region shrinks and the
// rest creeps (benchmarks/RESULTS.md: 60–135 iterations, and the clean
// 10 Hz log at max_iterations). So a free parameter that stays on its
// bound for kBoundStallIterations accepted steps is held there, the rest
// solved without it (a Gauss–Newton problem again); then the KKT sign
// decides: one whose cost gradient points into the box is released and
// the fit resumed.
constexpr int kBoundStallIterations = 3;
constexpr int kMaxActiveSetRounds = 6;

// Stops the solve when a watched damping parameter stalls at its lower
// bound: for kBoundStallIterations accepted steps in a row it is on the
// bound, or within 1e-3 of its starting distance and has at least halved
// that distance (the geometric creep of a trust-region step towards a
// bound it does not quite reach). It
// reads the parameters of every iteration
// (Solver::Options::update_state_every_iteration).
class BoundStallCallback final : public ceres::IterationCallback {
 public:
  BoundStallCallback(ShootingProblem* sp, const std::array<bool, P>& held) : sp_(sp), held_(held) {
    for (int i = 0; i < P; ++i) start_[i] = distance_[i] = Distance(i);
  }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration == 0 || !it.step_is_successful) return ceres::SOLVER_CONTINUE;
    bool stop = false;
    for (int i = kLogParams; i < P; ++i) {
      if (held_[i]) continue;
      const double d = Distance(i);
      // Near the bound only: a coefficient falling fast from a poor start
      // halves its distance too, far from the bound.
      const bool creeping =
          std::isfinite(d) && (d <= 0.0 || (d <= 0.5 * distance_[i] && d <= 1e-3 * start_[i]));
      distance_[i] = d;
      count_[i] = creeping ? count_[i] + 1 : 0;
      stalled_[i] = count_[i] >= kBoundStallIterations;
      stop = stop || stalled_[i];
    }
    return stop ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }
  const std::array<bool, P>& stalled() const { return stalled_; }

 private:
  // q_i above its lower bound (inf without one).
  double Distance(int i) {
    const double* q = sp_->theta_block();
    return q[i] - sp_->problem().GetParameterLowerBound(q, i);
  }
  ShootingProblem* sp_;
  const std::array<bool, P>& held_;
  std::array<double, P> start_{}, distance_{};  // at the solve's start, at the last step
  std::array<int, P> count_{};
  std::array<bool, P> stalled_{};
};

// The parameters of `active` (held on their bound) whose cost gradient
// points into the box: moving them off the bound lowers the cost.
std::array<bool, P> ReleasedFromBound(ShootingProblem* sp, const HullIdentifierOptions& o,
                                      const std::array<bool, P>& active) {
  std::array<bool, P> released{};
  sp->Hold({});  // the full gradient of the θ block, in q
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {sp->theta_block()};
  eo.num_threads = o.threads;
  std::vector<double> g;
  double cost = 0.0;
  const bool ok = sp->problem().Evaluate(eo, &cost, nullptr, &g, nullptr);
  const double* q = sp->theta_block();
  for (int i = 0; i < P && ok; ++i) {
    if (!active[i]) continue;
    const double lo = sp->problem().GetParameterLowerBound(q, i);
    // On the lower bound, dC/dq < 0 says up is downhill; on the upper, > 0.
    released[i] = std::abs(q[i] - lo) <= std::abs(sp->problem().GetParameterUpperBound(q, i) - q[i])
                      ? g[i] < 0
                      : g[i] > 0;
  }
  return released;
}

// One Ceres solve with the bounds as an active set (above). `active`
// enters as the parameters held on their bound at the start and leaves as
// those held at the end; the problem is left with only the fixed ones
// held. The iterations of every round are added to `iterations`, at most
// `so.max_num_iterations` over the rounds. Returns the last round's
// summary.
ceres::Solver::Summary SolveWithActiveBounds(ShootingProblem* sp, const HullIdentifierOptions& o,
                                             ceres::Solver::Options so, std::array<bool, P>* active,
                                             int* iterations, double* solver_time_s) {
  std::array<bool, P> fixed{};
  for (int i = 0; i < P; ++i) fixed[i] = o.fixed[i].has_value();
  const int budget = so.max_num_iterations;
  int used = 0;
  ceres::Solver::Summary cs;
  so.update_state_every_iteration = true;
  for (int round = 0; round < kMaxActiveSetRounds; ++round) {
    std::array<bool, P> held;
    for (int i = 0; i < P; ++i) held[i] = fixed[i] || (*active)[i];
    sp->Hold(held);
    BoundStallCallback stall(sp, held);
    so.callbacks = {&stall};
    so.max_num_iterations = std::max(1, budget - used);
    ceres::Solve(so, &sp->problem(), &cs);
    used += static_cast<int>(cs.iterations.size()) - 1;
    *solver_time_s += cs.total_time_in_seconds;
    if (cs.termination_type == ceres::USER_SUCCESS) {
      double* q = sp->theta_block();
      for (int i = 0; i < P; ++i)
        if (stall.stalled()[i]) {
          (*active)[i] = true;
          q[i] = sp->problem().GetParameterLowerBound(q, i);  // onto it, from its creep
        }
      if (used < budget && round + 1 < kMaxActiveSetRounds) continue;
      // Out of iterations or rounds with parameters still stalling: what
      // Ceres would have said at the limit.
      cs.termination_type = ceres::NO_CONVERGENCE;
      cs.message = "Maximum number of iterations reached while holding parameters at a bound.";
      break;
    }
    if (cs.termination_type != ceres::CONVERGENCE) break;
    const std::array<bool, P> released = ReleasedFromBound(sp, o, *active);
    if (std::find(released.begin(), released.end(), true) == released.end()) break;
    for (int i = 0; i < P; ++i) (*active)[i] = (*active)[i] && !released[i];
    if (used >= budget) {
      cs.termination_type = ceres::NO_CONVERGENCE;
      break;
    }
  }
  *iterations += used;
  sp->Hold(fixed);
  return cs;
}

// ---- The coarse first fit (equations.md §13.3) ----
//
// From a start far from the optimum (the benchmark's poor start: masses
// ×¼, linear damping ×4, every time constant 16× too short) a free run
// over a 5 s segment leaves the log within a fraction of it, and the fit
// falls into a wrong basin: the sway of a τ_y = 0 log, driven only by
// m11 u r, is damped away (m22, Yv, Yvv → ×6, ×9, 1e6) or the iterations
// run out (benchmarks/RESULTS.md, 20 Hz and 100 Hz poor starts). On
// segments of kCoarseSegmentFraction of the length, each free run stays
// near the data it starts from, and the same starts converge; the fit on
// the configured segments then starts at that optimum (a few iterations).
constexpr double kCoarseSegmentFraction = 0.4;  // of segment_length_s (2 s of the default 5 s)
// Without a σ to estimate there is one fit, and the coarse one runs only
// when the start's cost per measurement residual is above this (an RMS
// residual of ~14 σ; good starts measured 1–150, poor ones 700–6e7).
constexpr double kFarStartCost = 100.0;
constexpr double kCoarseTolerance = 1e-6;  // relative cost / step change that ends the coarse fit

// A coarse fit's outcome, for the fit on the configured segments.
struct CoarseResult {
  bool ok = false;  // the solve ended finite
  double cost = kNaN;
  HullParams theta;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  std::array<double, 3> log_gain{};  // log g (0 without a gain block)
  std::vector<Vec6d> states;         // per configured segment of sp, its start
  std::array<double, kIdentChannels> sigma{};
  std::array<bool, P> active{};  // held on a bound
};

// The coarse fit from `from` (and sp's b, g and σ): θ, b, g, each configured
// segment's initial state as the coarse free run predicts it, the
// parameters held on a bound and, with `estimate`, σ̂ from its residuals.
CoarseResult CoarseFit(const ShootingProblem& sp, const HullParams& from,
                       const std::vector<IdentificationLog>& logs,
                       const std::vector<LogPlan>& plans, const std::vector<SmoothedLog>& smoothed,
                       const HullIdentifierOptions& o, bool estimate,
                       const std::array<double, kIdentChannels>& sigma,
                       HullIdentificationResult* res) {
  HullIdentifierOptions oc = o;
  oc.segment_length_s = kCoarseSegmentFraction * o.segment_length_s;
  // It only has to find the basin: the final fit polishes.
  oc.function_tolerance = std::max(o.function_tolerance, kCoarseTolerance);
  oc.parameter_tolerance = std::max(o.parameter_tolerance, kCoarseTolerance);
  std::vector<LogPlan> coarse_plans = PlanLogs(logs, oc);
  for (std::size_t l = 0; l < logs.size(); ++l) coarse_plans[l].max_speed = plans[l].max_speed;
  ShootingProblem coarse(logs, coarse_plans, smoothed, from, oc);
  coarse.set_bias(sp.bias_vector());
  std::copy_n(sp.log_gain(), 3, coarse.log_gain());
  coarse.SetNoiseStd(sigma, res->used);
  CoarseResult out;
  const ceres::Solver::Summary cs =
      SolveWithActiveBounds(&coarse, oc, SolverOptions(oc), &out.active, &res->summary.iterations,
                            &res->summary.solver_time_s);
  ++res->summary.fits;
  out.ok = cs.termination_type != ceres::FAILURE && std::isfinite(cs.final_cost);
  if (!out.ok) return out;
  out.cost = cs.final_cost;
  out.theta = coarse.theta();
  out.bias = coarse.bias_vector();
  std::copy_n(coarse.log_gain(), 3, out.log_gain.begin());
  // Each configured segment's start, from the coarse segment holding it.
  const std::vector<SegmentRef>& cseg = coarse.segments();
  for (const SegmentRef& s : sp.segments()) {
    std::size_t j = 0;
    while (!(cseg[j].log == s.log && cseg[j].first <= s.first &&
             (s.first < cseg[j].last || !cseg[j].has_next)))
      ++j;
    const Vec6d x0 = Eigen::Map<const Vec6d>(cseg[j].state);
    out.states.push_back(SimulateSamples(logs[s.log], cseg[j].first, s.first, out.theta, out.bias,
                                         x0, o.substeps, plans[s.log].max_speed,
                                         coarse.gain_vector())
                             .back());
  }
  out.sigma = sigma;
  if (estimate) ReestimateNoiseStd(coarse, oc, res->noise_estimated, &out.sigma);
  return out;
}

// A coarse result into sp (components nothing observes keep their state).
void ApplyCoarse(const CoarseResult& c, const std::vector<LogPlan>& plans, bool estimate,
                 ShootingProblem* sp, std::array<double, kIdentChannels>* sigma,
                 std::array<bool, P>* active, const HullIdentificationResult& res) {
  for (std::size_t k = 0; k < sp->segments().size(); ++k) {
    const SegmentRef& s = sp->segments()[k];
    if (!c.states[k].allFinite()) continue;
    for (int i = 0; i < 6; ++i)
      if (!plans[s.log].held[i]) s.state[i] = c.states[k][i];
  }
  sp->set_theta(c.theta);
  sp->set_bias(c.bias);
  std::copy(c.log_gain.begin(), c.log_gain.end(), sp->log_gain());
  *active = c.active;
  if (estimate) {
    *sigma = c.sigma;
    sp->SetNoiseStd(*sigma, res.used);
  }
}

// 3.–4. The coarse fit (above), then the fit on the configured segments;
// with σ to estimate, σ̂ after each (so two fits, as before the coarse
// one existed), and without, the coarse fit only from a far start.
// Returns Ceres' summary of the last fit; `sigma` ends as the final
// weights' σ.
ceres::Solver::Summary Fit(ShootingProblem* sp, const std::vector<IdentificationLog>& logs,
                           const std::vector<LogPlan>& plans,
                           const std::vector<SmoothedLog>& smoothed, const HullIdentifierOptions& o,
                           const HullParams* alternative, std::array<double, kIdentChannels>* sigma,
                           HullIdentificationResult* res) {
  const bool estimate = std::find(res->noise_estimated.begin(), res->noise_estimated.end(), true) !=
                        res->noise_estimated.end();
  HullIdentificationSummary& sum = res->summary;
  std::array<bool, P> active{};  // held on a bound, carried into the next fit
  const bool coarse =
      estimate || !(CurrentCost(sp, o) <= kFarStartCost * double(sp->measurements()));
  bool coarse_ok = false;
  if (coarse) {
    CoarseResult c = CoarseFit(*sp, sp->theta(), logs, plans, smoothed, o, estimate, *sigma, res);
    // A second start (equations.md §13.3): from a given `initial`, the
    // coarse fit from the equation-error start too; the lower cost goes on
    // (the same weights and segments, so the costs compare).
    if (alternative) {
      CoarseResult a =
          CoarseFit(*sp, *alternative, logs, plans, smoothed, o, estimate, *sigma, res);
      if (a.ok && !(c.ok && c.cost <= a.cost)) {
        res->warnings.push_back("the coarse fit from `initial` ended at cost " + Num(c.cost) +
                                ", from the equation-error start at " + Num(a.cost) +
                                "; continued from the equation-error start's");
        c = std::move(a);
      }
    }
    coarse_ok = c.ok;
    if (coarse_ok) ApplyCoarse(c, plans, estimate, sp, sigma, &active, *res);
  }
  const int fits = estimate && !coarse_ok ? 2 : 1;
  ceres::Solver::Summary cs;
  for (int f = 0; f < fits; ++f) {
    cs = SolveWithActiveBounds(sp, o, SolverOptions(o), &active, &sum.iterations,
                               &sum.solver_time_s);
    ++sum.fits;
    if (estimate) {
      ReestimateNoiseStd(*sp, o, res->noise_estimated, sigma);
      sp->SetNoiseStd(*sigma, res->used);
    }
  }
  return cs;
}

// The summary, θ, b and σ of the fit; a stop short of convergence is a
// warning.
void TakeFit(const ceres::Solver::Summary& cs, const ShootingProblem& sp,
             const HullIdentifierOptions& o, const std::array<double, kIdentChannels>& sigma,
             HullIdentificationResult* res) {
  using Status = HullIdentificationSummary::Status;
  HullIdentificationSummary& sum = res->summary;
  sum.termination = ceres::TerminationTypeToString(cs.termination_type);
  sum.message = cs.message;
  sum.initial_cost = cs.initial_cost;
  sum.final_cost = cs.final_cost;
  sum.segments = static_cast<int>(sp.segments().size());
  sum.residuals = cs.num_residuals;
  sum.parameters = sp.free_parameters();
  sum.status = cs.termination_type == ceres::CONVERGENCE      ? Status::kConverged
               : cs.termination_type == ceres::NO_CONVERGENCE ? Status::kNoConvergence
                                                              : Status::kFailure;
  if (sum.status == Status::kNoConvergence)
    res->warnings.push_back("Ceres stopped at max_iterations (" + std::to_string(o.max_iterations) +
                            ") before converging: " + cs.message);
  if (sum.status == Status::kFailure) res->warnings.push_back("Ceres failed: " + cs.message);
  res->theta = sp.theta();
  // exp(log m) may differ from the fixed value in the last bit.
  for (int i = 0; i < P; ++i) {
    if (o.fixed[i]) res->theta[i] = *o.fixed[i];
    res->at_bound[i] = sp.AtBound(i);
  }
  res->bias = sp.bias_vector();
  res->gain = sp.gain_vector();
  for (int c = 0; c < kIdentChannels; ++c) res->noise_std[c] = res->used[c] ? sigma[c] : kNaN;
}

// After a failed solve the Jacobian is not finite, and SuiteSparseQR
// would only fail on it too (printing through CHOLMOD, which no Ceres option
// silences).
bool Solved(const HullIdentificationSummary& sum) {
  return sum.status != HullIdentificationSummary::Status::kFailure && std::isfinite(sum.final_cost);
}

// The θ held for the covariance: fixed, or on a bound (equations.md §13.6).
std::array<bool, P> Held(const HullIdentificationResult& res) {
  std::array<bool, P> held{};
  for (int i = 0; i < P; ++i) held[i] = res.fixed[i] || res.at_bound[i];
  return held;
}

// Whether anything has a covariance: a free θ off its bounds, or an
// estimated bias or input gain.
bool HasFreeParameters(const HullIdentificationResult& res, const HullIdentifierOptions& o) {
  const std::array<bool, P> held = Held(res);
  return std::find(held.begin(), held.end(), false) != held.end() || o.estimate_bias ||
         o.input_gain.identified();
}

// Of the θ block: log m for the masses, the coefficient itself for damping.
struct ParameterCovariance {
  Eigen::Matrix<double, P, P, Eigen::RowMajor> q =
      Eigen::Matrix<double, P, P, Eigen::RowMajor>::Zero();
  Eigen::Matrix3d bias = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d log_gain = Eigen::Matrix3d::Zero();
};

// 5. Covariance of the θ block (and b) with the final weights, the
// parameters at a bound held there like the fixed ones (a one-sided
// optimum has no quadratic approximation across its bound, and the others'
// covariance is the one conditional on it); sets summary.covariance_ok.
ParameterCovariance ComputeCovariance(ShootingProblem* sp, const HullIdentifierOptions& o,
                                      HullIdentificationResult* res) {
  sp->Hold(Held(*res));
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = o.threads;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {sp->theta_block(), sp->theta_block()}};
  if (o.estimate_bias) blocks.push_back({sp->bias(), sp->bias()});
  if (o.input_gain.identified()) blocks.push_back({sp->log_gain(), sp->log_gain()});
  ParameterCovariance out;
  bool& ok = res->summary.covariance_ok;
  ok = Solved(res->summary) && HasFreeParameters(*res, o) && cov.Compute(blocks, &sp->problem());
  if (ok) ok = cov.GetCovarianceBlock(sp->theta_block(), sp->theta_block(), out.q.data());
  if (ok && o.estimate_bias) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> b;
    cov.GetCovarianceBlock(sp->bias(), sp->bias(), b.data());
    out.bias = b;
  }
  if (ok && o.input_gain.identified()) {
    // In the ambient log g (A Σ_φ Aᵀ): what EstimateGainParameters needs.
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> g;
    cov.GetCovarianceBlock(sp->log_gain(), sp->log_gain(), g.data());
    out.log_gain = g;
  }
  return out;
}

// Std and 95 % intervals of θ and b; NaN where the covariance failed.
void SetIntervals(const ParameterCovariance& cov, HullIdentificationResult* res) {
  const bool ok = res->summary.covariance_ok;
  const auto& C = cov.q;
  for (int i = 0; i < P; ++i) {
    const double th = res->theta[i];
    if (res->at_bound[i]) {
      res->std_dev[i] = 0.0;
      res->lower95[i] = res->upper95[i] = th;
      res->flag[i] = "at bound";
      continue;
    }
    if (res->fixed[i]) {
      res->std_dev[i] = 0.0;
      res->lower95[i] = res->upper95[i] = th;
      res->flag[i] = "fixed";
      continue;
    }
    if (!ok || !(C(i, i) >= 0)) {
      res->std_dev[i] = res->lower95[i] = res->upper95[i] = kNaN;
      res->flag[i] = "no covariance";
      continue;
    }
    if (i >= kLogParams) {
      // A damping coefficient: the interval in θ itself, cut at its bounds.
      const double sd = std::sqrt(C(i, i));
      res->std_dev[i] = sd;
      res->lower95[i] = std::max(th - kZ95 * sd, res->lower_bound[i]);
      res->upper95[i] = std::min(th + kZ95 * sd, res->upper_bound[i]);
      continue;
    }
    // A mass: delta method for the std; the interval is the log-scale one
    // mapped back, so it stays positive.
    const double sl = std::sqrt(C(i, i));
    res->std_dev[i] = th * sl;
    res->lower95[i] = th * std::exp(-kZ95 * sl);
    res->upper95[i] = th * std::exp(kZ95 * sl);
  }
  for (int i = 0; i < 3; ++i) res->bias_std[i] = ok ? std::sqrt(cov.bias(i, i)) : kNaN;
}

// The RMS of each logged force, the unit of the bias columns in
// UndeterminedParameters.
Eigen::Vector3d ForceScale(const std::vector<IdentificationLog>& logs) {
  Eigen::Vector3d force_scale;
  for (int i = 0; i < 3; ++i) {
    double ss = 0.0, cnt = 0.0;
    for (const IdentificationLog& log : logs)
      for (const Eigen::Vector3d& tau : log.tau_b) ss += tau[i] * tau[i], cnt += 1;
    force_scale[i] = ss > 0 ? std::sqrt(ss / cnt) : 1.0;
  }
  return force_scale;
}

bool Contains(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The parameters the fit ran off or the Jacobian does not determine, named
// in `undetermined`, the failure message and the flags. Union: a θ driven
// towards 0 has a vanishing log-θ column, so it is usually in both.
void MarkUndetermined(ShootingProblem* sp, const std::vector<IdentificationLog>& logs,
                      const HullIdentifierOptions& o, const std::vector<std::string>& ran_off,
                      HullIdentificationResult* res) {
  const bool ok = res->summary.covariance_ok;
  std::vector<std::string> found;
  if (!ok) found = UndeterminedParameters(*sp, o, Held(*res), res->initial, ForceScale(logs));
  for (int i = 0; i < P; ++i) {
    const std::string_view nm = HullParams::kNames[i];
    if (Contains(found, nm) || Contains(ran_off, nm)) res->undetermined.emplace_back(nm);
  }
  for (const char* b : {"bias_x", "bias_y", "bias_n"})
    if (Contains(found, b)) res->undetermined.emplace_back(b);
  for (const std::string& g : o.input_gain.names)
    if (Contains(found, g)) res->undetermined.push_back(g);
  const char* pronoun = res->undetermined.size() == 1 ? "it" : "them";
  res->failure = HullFitFailure::kUndetermined;
  res->failure_message =
      "the logs do not determine " + Join(res->undetermined) +
      (ok ? std::string(" (the fit drove them to 0 or infinity)") : " (rank-deficient Jacobian)") +
      ": excite " + pronoun + " more, or hold " + pronoun + " with `fixed`";
  for (int i = 0; i < P; ++i)
    if (Contains(res->undetermined, HullParams::kNames[i])) res->flag[i] = "undetermined";
}

// Whether θ is a hull: a failed or diverged solve, or parameters the logs
// do not determine, set `failure`.
void DiagnoseFailure(ShootingProblem* sp, const std::vector<IdentificationLog>& logs,
                     const HullIdentifierOptions& o, HullIdentificationResult* res) {
  const HullIdentificationSummary& sum = res->summary;
  // A mass exp(log m) at 0 or inf, or an infinite damping: the fit ran a
  // parameter off, which no data that determined it would allow. (A
  // damping at 0 is on its bound, not off.)
  std::vector<std::string> ran_off;
  for (int i = 0; i < P; ++i)
    if (!((i < kLogParams ? res->theta[i] > 0 : res->theta[i] >= res->lower_bound[i]) &&
          std::isfinite(res->theta[i])))
      ran_off.emplace_back(HullParams::kNames[i]);
  if (!Solved(sum) || !res->bias.allFinite() || !res->gain.allFinite()) {
    res->failure = HullFitFailure::kSolver;
    res->failure_message =
        sum.status == HullIdentificationSummary::Status::kFailure
            ? "Ceres failed (" + sum.termination + "): " + sum.message
            : "the fit diverged: the cost or the bias is not finite (" + sum.message + ")";
  } else if (sum.status == HullIdentificationSummary::Status::kNoConvergence) {
    // A θ short of the optimum is no estimate, and its covariance is not
    // the estimate's: the issue-16 rule "no fit exits 0 unconverged".
    res->failure = HullFitFailure::kSolver;
    res->failure_message =
        "Ceres stopped at solver.max_iterations = " + std::to_string(o.max_iterations) +
        " before converging (" + sum.message + "): raise it or give a better `initial`";
  } else if (!ran_off.empty() || (!sum.covariance_ok && HasFreeParameters(*res, o))) {
    MarkUndetermined(sp, logs, o, ran_off, res);
  }
  if (Solved(sum) && !sum.covariance_ok && HasFreeParameters(*res, o))
    res->warnings.push_back(
        "the covariance could not be computed (rank-deficient Jacobian); std and intervals are "
        "NaN");
}

// Correlations of the free θ, and the warnings and flags for a large
// relative std or |correlation|.
void CorrelationsAndWarnings(const ParameterCovariance& cov, const HullIdentifierOptions& o,
                             HullIdentificationResult* res) {
  res->correlation.setIdentity();
  if (!res->summary.covariance_ok) return;
  const auto& C = cov.q;
  const std::array<bool, P> held = Held(*res);
  for (int i = 0; i < P; ++i)
    for (int j = 0; j < P; ++j)
      if (i != j && !held[i] && !held[j])
        res->correlation(i, j) = C(i, j) / std::sqrt(C(i, i) * C(j, j));
  for (int i = 0; i < P; ++i) {
    if (held[i]) continue;
    const double rel = res->std_dev[i] / res->theta[i];
    if (rel > o.warn_relative_std) {
      res->flag[i] = "poorly excited";
      res->warnings.push_back(std::string(HullParams::kNames[i]) + ": relative std " + Num(rel) +
                              " > " + Num(o.warn_relative_std) + " (poorly excited)");
    }
  }
  for (GainEstimate& g : res->gain_estimates) {
    const double rel = g.std_dev / g.value;
    if (rel > o.warn_relative_std) {
      g.flag = "poorly excited";
      res->warnings.push_back(g.name + ": relative std " + Num(rel) + " > " +
                              Num(o.warn_relative_std) +
                              " (poorly excited: with the coefficients it scales free, the data "
                              "see it only through the Coriolis and Munk couplings)");
    }
  }
  for (int i = 0; i < P; ++i)
    for (int j = i + 1; j < P; ++j)
      if (std::abs(res->correlation(i, j)) > o.warn_correlation) {
        res->warnings.push_back(std::string(HullParams::kNames[i]) + " and " +
                                std::string(HullParams::kNames[j]) + ": correlation " +
                                Num(res->correlation(i, j)) + " (|.| > " + Num(o.warn_correlation) +
                                ")");
        for (int k : {i, j})
          if (res->flag[k].empty()) res->flag[k] = "correlated";
      }
}

// A τ component that is 0 in every log (a twin-thruster hull has no τ_y)
// leaves its DOF excited only through the Coriolis couplings (τ_y = 0:
// sway through m11 u r alone), so the DOF's coefficients rest on weak
// information (equations.md §13.8). Named with their std, so the user sees
// how weak, rather than a generic warning.
void AbsentInputWarnings(const std::vector<IdentificationLog>& logs,
                         HullIdentificationResult* res) {
  static constexpr std::array<const char*, 3> kTau = {"tau_x", "tau_y", "tau_n"};
  static constexpr std::array<const char*, 3> kVia = {
      "surge is excited only through the coupling m22 v r",
      "sway is excited only through the coupling m11 u r",
      "yaw is excited only through the Munk moment (m22 - m11) u v"};
  for (int j = 0; j < 3; ++j) {
    bool absent = true;
    for (const IdentificationLog& log : logs)
      for (const Eigen::Vector3d& tau : log.tau_b) absent = absent && tau[j] == 0.0;
    if (!absent) continue;
    std::string weak;
    // θ order: masses m11 m22 m33, linear Xu Yv Nr, quadratic Xuu Yvv Nrr.
    for (int i : {j, 3 + j, 6 + j}) {
      if (res->fixed[i]) continue;
      weak += (weak.empty() ? "" : ", ") + std::string(HullParams::kNames[i]) + " = " +
              Num(res->theta[i]);
      if (res->at_bound[i])
        weak += " (at bound)";
      else
        weak += " +- " + Num(res->std_dev[i]) + " (relative std " +
                Num(res->std_dev[i] / std::abs(res->theta[i])) + ")";
    }
    if (weak.empty()) continue;
    res->warnings.push_back(std::string(kTau[j]) + " is 0 in every log: " + kVia[j] +
                            "; weakly determined: " + weak);
  }
}

// Σ (x̂ − z)² and Σ (z − z̄)² per channel, pooled over logs (equations.md §13
// NRMSE), and the samples they cover.
struct ErrorSums {
  std::array<double, kIdentChannels> error{}, variation{};
};

// Adds the samples `from` … of a free run x that starts at sample i0.
void Accumulate(const IdentificationLog& log, const LogPlan& plan, std::size_t i0,
                const std::vector<Vec6d>& x, std::size_t from, ErrorSums* sums, long* count) {
  for (int c = 0; c < kIdentChannels; ++c) {
    if (!plan.used[c]) continue;
    double mean = 0;
    for (std::size_t k = from; k < x.size(); ++k) mean += log.z[i0 + k][c];
    mean /= double(x.size() - from);
    for (std::size_t k = from; k < x.size(); ++k) {
      const double e = x[k][c] - log.z[i0 + k][c], d = log.z[i0 + k][c] - mean;
      sums->error[c] += e * e;
      sums->variation[c] += d * d;
    }
  }
  *count += static_cast<long>(x.size() - from);
}

// 6. Simulated versus logged: a free run over each estimation part from
// the first segment's state, and over the hold-out from the state the
// last segment predicts at its start.
void ComputeNrmse(const std::vector<IdentificationLog>& logs, const std::vector<LogPlan>& plans,
                  const ShootingProblem& sp, const HullIdentifierOptions& o,
                  HullIdentificationResult* res) {
  ErrorSums est, val;
  const HullParams theta = res->theta;
  for (std::size_t l = 0, s = 0; l < logs.size(); ++l) {
    const LogPlan& plan = plans[l];
    const SegmentRef& first = sp.segments()[s];
    const SegmentRef& last = sp.segments()[s + plan.starts.size() - 1];
    s += plan.starts.size();
    Vec6d x0 = Eigen::Map<const Vec6d>(first.state);
    const std::vector<Vec6d> x_est = SimulateSamples(logs[l], 0, plan.est_end, theta, res->bias, x0,
                                                     o.substeps, plan.max_speed, res->gain);
    Accumulate(logs[l], plan, 0, x_est, 0, &est, &res->samples_estimation);
    if (plan.est_end + 1 < logs[l].size()) {
      const Vec6d xl = Eigen::Map<const Vec6d>(last.state);
      const Vec6d xe = SimulateSamples(logs[l], last.first, plan.est_end, theta, res->bias, xl,
                                       o.substeps, plan.max_speed, res->gain)
                           .back();
      const std::vector<Vec6d> x_val =
          SimulateSamples(logs[l], plan.est_end, logs[l].size() - 1, theta, res->bias, xe,
                          o.substeps, plan.max_speed, res->gain);
      Accumulate(logs[l], plan, plan.est_end, x_val, 1, &val, &res->samples_validation);
    }
  }
  const auto nrmse = [&](const ErrorSums& e, int c) {
    return res->used[c] && e.variation[c] > 0 ? std::sqrt(e.error[c] / e.variation[c]) : kNaN;
  };
  for (int c = 0; c < kIdentChannels; ++c) {
    res->nrmse_estimation[c] = nrmse(est, c);
    res->nrmse_validation[c] = nrmse(val, c);
  }
}

}  // namespace

HullIdentificationResult IdentifyHull(const std::vector<IdentificationLog>& logs,
                                      const HullIdentifierOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  Validate(logs, o);
  std::vector<LogPlan> plans = PlanLogs(logs, o);
  HullIdentificationResult res;
  res.used = UsedChannels(plans);

  // 1. Start; 2. the segments, in the problem.
  const std::vector<SmoothedLog> smoothed = SmoothLogs(logs, o);
  SetMaxSpeeds(smoothed, &plans);
  const EquationErrorResult ee = EquationErrorStart(logs, smoothed, plans, o);
  HullParams start = StartingTheta(ee, o, &res);
  for (int i = 0; i < P; ++i) {
    res.lower_bound[i] = o.lower[i].value_or(0.0);
    res.upper_bound[i] = o.upper[i].value_or(std::numeric_limits<double>::infinity());
  }
  ShootingProblem sp(logs, plans, smoothed, start, o);
  if (o.estimate_bias) sp.set_bias(ee.bias);
  res.has_bias = o.estimate_bias;
  res.has_gain = o.input_gain.identified();

  // 3.–4. Fit, with σ re-estimation, from a start whose cost is finite.
  std::array<double, kIdentChannels> sigma = FirstNoiseStd(logs, plans, o, &res);
  sp.SetNoiseStd(sigma, res.used);
  if (!FindFiniteStart(&sp, o, &res))
    res.warnings.push_back("the cost is not finite at the start nor at any scanned alternative");
  res.initial = sp.theta();
  for (int i = 0; i < P; ++i)
    if (o.fixed[i]) res.initial[i] = *o.fixed[i];
  // With a given `initial`, the equation-error start is the second start of
  // the coarse fit.
  std::optional<HullParams> alternative;
  if (std::any_of(o.initial.begin(), o.initial.end(),
                  [](const auto& v) { return v.has_value(); })) {
    alternative = ee.theta;
    for (int i = 0; i < P; ++i)
      if (o.fixed[i]) (*alternative)[i] = *o.fixed[i];
  }
  const ceres::Solver::Summary cs =
      Fit(&sp, logs, plans, smoothed, o, alternative ? &*alternative : nullptr, &sigma, &res);
  TakeFit(cs, sp, o, sigma, &res);
  res.discretization_std = sp.DiscretizationStd();
  if (AtNoiseFloor(sp, res.noise_estimated, sigma)) {
    res.exact_fit = true;
    res.warnings.push_back(
        "exact fit: every estimated noise std is at its floor (1e-9 of the channel's RMS); std "
        "and intervals are those of noise at that floor, i.e. the data determine the parameters "
        "to about that precision");
  } else if (AtDiscretizationLevel(res.noise_estimated, sigma, res.discretization_std)) {
    res.exact_fit = true;
    res.warnings.push_back(
        "exact fit: the estimated noise std are at the RK4 discretization error of the fit's "
        "integration (within " +
        Num(kExactFitDiscretization) +
        "x in RMS ratio); the log has no measurable noise, so std and intervals reflect the "
        "model/integration "
        "error, not noise, and an estimate several std from a reference is no misfit");
  }

  // 5. Covariance, then what it says about the fit.
  const ParameterCovariance cov = ComputeCovariance(&sp, o, &res);
  SetIntervals(cov, &res);
  res.log_gain_covariance = cov.log_gain;
  res.gain_estimates = EstimateGainParameters(o.input_gain, res.gain.array().log(), cov.log_gain,
                                              res.summary.covariance_ok);
  DiagnoseFailure(&sp, logs, o, &res);
  CorrelationsAndWarnings(cov, o, &res);
  AbsentInputWarnings(logs, &res);

  // 6. NRMSE.
  ComputeNrmse(logs, plans, sp, o, &res);
  res.summary.time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace usvtune
