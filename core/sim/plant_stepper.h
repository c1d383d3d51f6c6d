// The plant over one controller period with τ held (equations.md §9.1):
// `substeps` classic RK4 steps (9.1) of h = Ts / substeps on x = [η; ν],
// with the right-hand side (9.2),
//
//   F(t, x) = [J(ψ) ν;  M⁻¹ (τ_k + τ_w(t, ψ, ν) − C(ν) ν − D(ν) ν)],
//
// τ_w evaluated at every stage's time and state (§3.1).
//
// Trigonometry dominates the step, so an RK4 step calls no sin/cos
// (equations.md §3.1 and §9.1, "Code choice"): the disturbance sinusoids
// come from phasors at the stage times t0, t0 + h/2, t0 + h, advanced by
// exact angle addition, and the stage headings ψ0 + δ from cos ψ0, sin ψ0
// rotated by the small δ, whose sin/cos a short Taylor series gives to full
// double precision (truncation below 1e-18 for |δ| < 0.01). The values where
// a step ends start the next one; since each carried step adds a rounding
// or two, they are recomputed exactly every kRefreshSteps steps, so the
// drift stays within ~1e-14.
//
// Given a DisturbanceTable of the same grid (core/model/disturbance_table.h),
// a step reads ζ(t) and the time-only force at its stage times from it
// instead of summing them (equations.md §9.1, "Disturbance table"): the
// table holds the values this class would compute, so the bits are the same.
// Steps must then come in period order k = 0, 1, … at t = k Ts, as the
// simulator's loops make them; any other call leaves the table for the
// direct evaluation for the rest of the run.
//
// One PlantStepper serves one run: it lives on the stack of the run loop,
// holds references to the hull, the disturbance and the table (which must
// outlive it), and allocates nothing and makes no virtual call.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "core/model/disturbance.h"
#include "core/model/disturbance_table.h"
#include "core/model/vessel_model.h"
#include "core/model/vessel_rk4.h"
#include "core/sim/heading_rotation.h"

namespace usvtune {

class PlantStepper {
 public:
  using State6 = Eigen::Matrix<double, 6, 1>;

  // h = Ts / substeps; substeps ≥ 1 (the scenario checks it).
  // `table`, when not null, must be disturbance's table; one of another
  // grid is ignored.
  PlantStepper(const HullParams& plant, const DisturbanceSum& disturbance, double Ts, int substeps,
               const DisturbanceTable* table = nullptr)
      : rates_(plant),
        disturbance_(disturbance),
        table_(table && table->Ts() == Ts && table->substeps() == substeps ? table : nullptr),
        Ts_(Ts),
        h_(Ts / substeps),
        substeps_(substeps),
        phased_(disturbance.phasable()) {
    if (phased_) disturbance_.FillPhasors(0.5 * h_, &half_step_);
  }

  // x(t + Ts) from x(t) under τ_b held over [t, t + Ts).
  State6 Step(double t, const State6& x, const Eigen::Vector3d& tau_b) {
    State6 out = x;
    const bool tabulated =
        table_ && period_ < table_->periods() && t == static_cast<double>(period_) * Ts_;
    if (table_ && !tabulated) {
      // Out of order: the direct evaluation from here on, its phasors
      // recomputed exactly at the next substep.
      table_ = nullptr;
      age_ = kRefreshSteps;
    }
    const long first_substep = period_ * substeps_;
    ++period_;
    for (int i = 0; i < substeps_; ++i) {
      const double t0 = t + i * h_;
      const double psi0 = out[2];
      const bool reuse = CarriedAt(t0, psi0);
      if (!reuse) age_ = 0;
      if (phased_ && !tabulated) disturbance_.FillStagePhasors(t0, reuse, half_step_, stage_);
      const double c0 = reuse ? cos_psi_ : std::cos(psi0);
      const double s0 = reuse ? sin_psi_ : std::sin(psi0);
      // Inlined (GCC's attribute): the stage state then stays in registers
      // across the four stages instead of going through memory per call.
      auto rotate = [&](const double* xs, double* cs, double* sn) __attribute__((always_inline)) {
        RotateHeading(c0, s0, xs[2] - psi0, xs[2], cs, sn);
      };
      if (tabulated) {
        const long j = first_substep + i;
        const double* stages[3] = {table_->Stage(j, 0), table_->Stage(j, 1), table_->Stage(j, 2)};
        auto force = [&](int stage, const double* xs, double* cs, double* sn, double* tau)
            __attribute__((always_inline)) {
          rotate(xs, cs, sn);
          const Eigen::Vector3d tw = disturbance_.EvaluateTabulated(
              stages[stage], *cs, *sn, Eigen::Vector3d(xs[3], xs[4], xs[5]));
          for (int d = 0; d < 3; ++d) tau[d] = tau_b[d] + tw[d];
        };
        VesselRk4Step(rates_, h_, out.data(), force);
      } else {
        // The stage times t0, t0 + h/2, t0 + h (as Rk4Step forms them).
        const double stage_t[3] = {t0, t0 + 0.5 * h_, t0 + h_};
        auto force = [&](int stage, const double* xs, double* cs, double* sn, double* tau) {
          rotate(xs, cs, sn);
          const Eigen::Vector3d tw =
              disturbance_.Evaluate(stage_t[stage], *cs, *sn, Eigen::Vector3d(xs[3], xs[4], xs[5]),
                                    phased_ ? &stage_[stage] : nullptr);
          for (int j = 0; j < 3; ++j) tau[j] = tau_b[j] + tw[j];
        };
        VesselRk4Step(rates_, h_, out.data(), force);
      }
      ++age_;
      t_end_ = t0 + h_;
      psi_end_ = out[2];
      RotateHeading(c0, s0, out[2] - psi0, out[2], &cos_psi_, &sin_psi_);
    }
    return out;
  }

  // cos ψ and sin ψ of the heading ψ at time t, when the last step ended
  // there with that heading (to rounding, without a sin/cos call); false,
  // and the outputs untouched, otherwise.
  bool CarriedHeading(double t, double psi, double* cos_psi, double* sin_psi) const {
    if (!CarriedAt(t, psi)) return false;
    *cos_psi = cos_psi_;
    *sin_psi = sin_psi_;
    return true;
  }

 private:
  // The table reproduces this refresh sequence.
  static constexpr int kRefreshSteps = DisturbanceTable::kRefreshSteps;

  // Whether the values carried from the last step hold at (t, ψ).
  bool CarriedAt(double t, double psi) const {
    return psi == psi_end_ && DisturbanceTable::CarriesTo(age_, t_end_, t);
  }

  // cos and sin of ψ = ψ0 + δ from those of ψ0.
  static void RotateHeading(double c0, double s0, double delta, double psi, double* c, double* s) {
    if (delta == 0.0) {
      *c = c0;
      *s = s0;
    } else if (std::abs(delta) < kSmallHeadingStep) {
      RotateBySmallAngle(c0, s0, delta, c, s);
    } else {
      *c = std::cos(psi);
      *s = std::sin(psi);
    }
  }

  VesselRates<double> rates_;  // the hull with M⁻¹'s reciprocals, once per run
  const DisturbanceSum& disturbance_;
  const DisturbanceTable* table_;
  long period_ = 0;  // of the next Step, in the table's order
  double Ts_;
  double h_;
  int substeps_;
  bool phased_;
  DisturbanceSum::Phasors half_step_;  // the rotation by ω h/2
  DisturbanceSum::Phasors stage_[3];   // at t0, t0 + h/2, t0 + h of the current step
  // Where the last step ended; age_ ≥ kRefreshSteps: nothing carried.
  int age_ = kRefreshSteps;
  double t_end_ = 0.0, psi_end_ = 0.0, cos_psi_ = 1.0, sin_psi_ = 0.0;
};

}  // namespace usvtune
