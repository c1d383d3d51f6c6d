// The tuning cost of one scenario run (equations.md §11):
//
//   J = w_e · E + w_u · effort + w_du · rate + penalty
//   E      = Ts Σ_{k<K} Σ_i Q_i e_i²        (ISE)
//          | Ts Σ_{k<K} Σ_i Q_i |e_i|       (IAE)
//          | Ts Σ_{k<K} Σ_i Q_i t_k |e_i|   (ITAE),   e = r − η
//   effort = Ts Σ_{k<K} Σ_i R_i (τ_i,k / s_i)²
//   rate   = Σ_{k=1}^{K−1} Σ_i R_i ((τ_i,k − τ_i,k−1) / s_i)² / Ts
//
// with the scale s_i = τ_max,i when the scenario limits τ, otherwise the
// force that gives the nominal hull 1 m/s² (1 rad/s² in yaw), s_i = m̂_ii:
// the effort is then the integral of the squared commanded acceleration,
// comparable across channels and hulls.
//
// Stability penalty: a run that leaves sim.error_bound / velocity_bound or
// turns non-finite stops at t_fail and costs P (1 + (T − t_fail)/T), so an
// earlier failure costs more and the optimiser feels the slope toward
// stability. Before simulating, each channel's linearized discrete closed
// loop (core/control/linear_analysis.h, κ = m̂_ii / m_ii) is checked: spectral
// radius ρ ≥ 1 costs P (2 + min(ρ − 1, 1)) + P/1000 without a simulation,
// more than any simulated failure (≤ 2P). The optional constraint
// ω0 ≥ k ωc costs the same way, P (2 + shortfall). A scenario the
// simulator refuses costs 4P. Nothing here throws for a bad candidate
// (STYLE.md "A cost function never throws").
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/sim/run_metrics.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {

enum class ErrorCriterion { kIse, kIae, kItae };
const char* ErrorCriterionName(ErrorCriterion c);

struct CostOptions {
  ErrorCriterion criterion = ErrorCriterion::kIse;
  Eigen::Vector3d Q = Eigen::Vector3d::Ones();  // error weights per channel (x, y, ψ)
  Eigen::Vector3d R = Eigen::Vector3d::Ones();  // effort/rate weights per body DOF (X, Y, N)
  double w_error = 1.0;                         // w_e
  double w_effort = 1e-3;                       // w_u
  double w_rate = 1e-5;                         // w_du
  double penalty = 1e6;                         // P; must lie far above any stable run's cost
  // k of the constraint ω0 ≥ k ωc on every channel; 0 turns it off.
  double min_bandwidth_ratio = 0.0;

  bool IsValid(std::string* error) const;
};

enum class CostStatus {
  kStable,          // the whole horizon ran
  kUnstableRun,     // the run failed at t_fail
  kLinearUnstable,  // rejected before simulating: ρ ≥ 1 on some channel
  kConstraint,      // rejected: ω0 < k ωc on some channel
  kInvalid,         // the simulator refused the scenario
};
const char* CostStatusName(CostStatus s);

// Every term of J, for the report.
struct CostBreakdown {
  CostStatus status = CostStatus::kStable;
  std::string message;  // why, when not stable
  double error = 0.0;   // E (unweighted by w_e)
  double effort = 0.0;  // normalized effort
  double rate = 0.0;    // normalized rate
  double penalty = 0.0;
  double total = 0.0;            // J
  double t_fail = 0.0;           // [s], kUnstableRun only
  double spectral_radius = 0.0;  // max over channels of the pre-check's ρ
  bool simulated = false;
};

// A sink for Simulator::Run: accumulates E, effort and rate; stores no
// trajectory.
class CostAccumulator {
 public:
  CostAccumulator(const CostOptions& options, double Ts, long K, const Eigen::Vector3d& scale);

  void operator()(const StepSample& s) {
    if (s.k >= K_) return;  // integrals over k = 0 … K−1 (equations.md §11)
    const double t = s.t;
    for (int i = 0; i < 3; ++i) {
      const double e = s.ref.r[i] - s.x[i];
      switch (criterion_) {
        case ErrorCriterion::kIse:
          error_ += Q_[i] * e * e;
          break;
        case ErrorCriterion::kIae:
          error_ += Q_[i] * std::abs(e);
          break;
        case ErrorCriterion::kItae:
          error_ += Q_[i] * t * std::abs(e);
          break;
      }
      const double tau = s.tau_b[i] * inv_scale_[i];
      effort_ += R_[i] * tau * tau;
      if (s.k > 0) {
        const double d = tau - tau_prev_[i];
        rate_ += R_[i] * d * d;
      }
      tau_prev_[i] = tau;
    }
  }

  double error() const { return Ts_ * error_; }
  double effort() const { return Ts_ * effort_; }
  double rate() const { return rate_ / Ts_; }

 private:
  ErrorCriterion criterion_;
  Eigen::Vector3d Q_, R_, inv_scale_;
  double Ts_;
  long K_;
  double error_ = 0.0, effort_ = 0.0, rate_ = 0.0;
  Eigen::Vector3d tau_prev_ = Eigen::Vector3d::Zero();
};

// The normalization s_i of effort and rate (see the file comment).
Eigen::Vector3d EffortScale(const Scenario& scenario);

// Max over channels of the spectral radius of the linearized discrete
// closed loop; +inf when the design fails.
double LinearSpectralRadius(const Scenario& scenario);

// J of one scenario (ADRC controller). Never throws for a bad candidate.
CostBreakdown EvaluateCost(const Scenario& scenario, const CostOptions& options);

// EvaluateCost in its two halves, for a caller that runs the simulation
// itself (the batched robust cost, analysis/robust_cost.h). The checks
// before simulating: true when the scenario must be simulated (`b` then
// holds the spectral radius), false when `b` is already the final cost.
// Never throws.
bool PrecheckCost(const Scenario& scenario, const CostOptions& options, CostBreakdown* b);
// The cost from a run's status and its accumulated terms (CostAccumulator's
// error(), effort(), rate()).
void FinishCost(const Scenario& scenario, const CostOptions& options, const RunStatus& status,
                double error, double effort, double rate, CostBreakdown* b);

}  // namespace usvtune
