#include "core/sim/cost.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "core/control/control_law.h"
#include "core/control/linear_analysis.h"

namespace usvtune {

const char* ErrorCriterionName(ErrorCriterion c) {
  switch (c) {
    case ErrorCriterion::kIse:
      return "ISE";
    case ErrorCriterion::kIae:
      return "IAE";
    case ErrorCriterion::kItae:
      return "ITAE";
  }
  return "?";
}

const char* CostStatusName(CostStatus s) {
  switch (s) {
    case CostStatus::kStable:
      return "stable";
    case CostStatus::kUnstableRun:
      return "unstable_run";
    case CostStatus::kLinearUnstable:
      return "linear_unstable";
    case CostStatus::kConstraint:
      return "constraint";
    case CostStatus::kInvalid:
      return "invalid";
  }
  return "?";
}

bool CostOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  auto nonneg = [&](const char* name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) why << name << " = " << v << " must be >= 0 and finite";
  };
  nonneg("w_error", w_error);
  if (why.str().empty()) nonneg("w_effort", w_effort);
  if (why.str().empty()) nonneg("w_rate", w_rate);
  if (why.str().empty()) nonneg("min_bandwidth_ratio", min_bandwidth_ratio);
  for (int i = 0; i < 3 && why.str().empty(); ++i) {
    if (!(Q[i] >= 0.0))
      why << "Q[" << i << "] = " << Q[i] << " must be >= 0";
    else if (!(R[i] >= 0.0))
      why << "R[" << i << "] = " << R[i] << " must be >= 0";
  }
  if (why.str().empty() && !(penalty > 0.0 && std::isfinite(penalty)))
    why << "penalty = " << penalty << " must be > 0 and finite";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

CostAccumulator::CostAccumulator(const CostOptions& options, double Ts, long K,
                                 const Eigen::Vector3d& scale)
    : criterion_(options.criterion),
      Q_(options.Q),
      R_(options.R),
      inv_scale_(scale.cwiseInverse()),
      Ts_(Ts),
      K_(K) {}

Eigen::Vector3d EffortScale(const Scenario& scenario) {
  if (scenario.controller.tau_max) return *scenario.controller.tau_max;
  // 1 m/s² (1 rad/s²) on the nominal hull.
  return {scenario.nominal.m11, scenario.nominal.m22, scenario.nominal.m33};
}

double LinearSpectralRadius(const Scenario& scenario) {
  const AdrcOptions& o = scenario.controller.adrc;
  const double Ts = scenario.sim.Ts;
  const bool pid = scenario.controller.type == ControllerOptions::Type::kPid;
  double rho = 0.0;
  for (int i = 0; i < 3; ++i) {
    // κ = b/b̂: the plant accelerates by m̂_ii/m_ii per unit of virtual input.
    const double kappa = scenario.nominal[i] / scenario.plant[i];
    if (pid) {
      const Eigen::Matrix4d M =
          ChannelPidClosedLoop(scenario.controller.pid.ChannelGains(i), kappa, Ts);
      const double r = M.eigenvalues().cwiseAbs().maxCoeff();
      if (!std::isfinite(r)) return std::numeric_limits<double>::infinity();
      rho = std::max(rho, r);
      continue;
    }
    const ObserverSpec spec = o.ChannelSpec(i);
    const DiscreteEso<double> eso = DesignDiscreteEso<double>(spec, o.omega0[i], Ts, o.form);
    const ChannelLaw law =
        ChannelLaw::FromBandwidth(o.omegac[i], o.b0, scenario.controller.feedforward);
    const double r = SpectralRadius(ChannelClosedLoop(eso, spec, law, kappa, Ts));
    if (!std::isfinite(r)) return std::numeric_limits<double>::infinity();
    rho = std::max(rho, r);
  }
  return rho;
}

bool PrecheckCost(const Scenario& scenario, const CostOptions& options, CostBreakdown* out) {
  CostBreakdown& b = *out;
  b = CostBreakdown{};
  const double P = options.penalty;
  auto reject = [&](CostStatus status, double excess, std::string message) {
    b.status = status;
    b.message = std::move(message);
    // Above every simulated failure (≤ 2P), rising with the excess so that
    // the optimiser still sees a slope.
    b.penalty = P * (2.0 + std::clamp(excess, 0.0, 1.0)) + 1e-3 * P;
    b.total = b.penalty;
    return false;
  };
  try {
    std::string why;
    if (!scenario.IsValid(&why)) {
      b.penalty = b.total = 4.0 * P;
      b.status = CostStatus::kInvalid;
      b.message = why;
      return false;
    }
    const AdrcOptions& o = scenario.controller.adrc;
    // ω0 ≥ k ωc is a rule between ADRC's observer and law.
    if (options.min_bandwidth_ratio > 0.0 &&
        scenario.controller.type == ControllerOptions::Type::kAdrc) {
      double shortfall = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double need = options.min_bandwidth_ratio * o.omegac[i];
        shortfall = std::max(shortfall, (need - o.omega0[i]) / need);
      }
      if (shortfall > 0.0) return reject(CostStatus::kConstraint, shortfall, "omega0 < k * omegac");
    }
    b.spectral_radius = LinearSpectralRadius(scenario);
    if (!(b.spectral_radius < 1.0))
      return reject(CostStatus::kLinearUnstable,
                    std::isfinite(b.spectral_radius) ? b.spectral_radius - 1.0 : 1.0,
                    "linearized closed loop has spectral radius >= 1");
    return true;
  } catch (const std::exception& e) {
    b = CostBreakdown{};
    b.status = CostStatus::kInvalid;
    b.message = e.what();
    b.penalty = b.total = 4.0 * P;
    return false;
  }
}

void FinishCost(const Scenario& scenario, const CostOptions& options, const RunStatus& st,
                double error, double effort, double rate, CostBreakdown* out) {
  CostBreakdown& b = *out;
  const double P = options.penalty;
  const SimOptions& so = scenario.sim;
  b.simulated = true;
  b.error = error;
  b.effort = effort;
  b.rate = rate;
  if (!st.stable) {
    b.status = CostStatus::kUnstableRun;
    b.message = RunFailureName(st.failure);
    b.t_fail = st.t_fail;
    // The terms of a failed run mean little; the penalty alone ranks it.
    b.penalty = P * (1.0 + (so.T - st.t_fail) / so.T);
    b.total = b.penalty;
    return;
  }
  b.total = options.w_error * b.error + options.w_effort * b.effort + options.w_rate * b.rate;
  if (!std::isfinite(b.total)) {
    b.status = CostStatus::kUnstableRun;
    b.message = "non-finite cost";
    b.penalty = b.total = 2.0 * P;
  }
}

CostBreakdown EvaluateCost(const Scenario& scenario, const CostOptions& options) {
  CostBreakdown b;
  if (!PrecheckCost(scenario, options, &b)) return b;
  try {
    const Simulator sim(scenario);
    const SimOptions& so = scenario.sim;
    CostAccumulator acc(options, so.Ts, so.steps(), EffortScale(scenario));
    const RunStatus st = sim.Run(acc);
    FinishCost(scenario, options, st, acc.error(), acc.effort(), acc.rate(), &b);
    return b;
  } catch (const std::exception& e) {
    b = CostBreakdown{};
    b.status = CostStatus::kInvalid;
    b.message = e.what();
    b.penalty = b.total = 4.0 * options.penalty;
    return b;
  }
}

}  // namespace usvtune
