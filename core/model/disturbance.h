// Environmental disturbance τ_w(t, η, ν): a sum of body-frame generalized
// forces (equations.md §3). Each term is a plain spec; DisturbanceSum compiles a list
// of them once into a form whose evaluation allocates nothing and makes no
// virtual call (it runs at every RK4 stage).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <variant>
#include <vector>

#include "core/model/waves.h"
#include "core/model/wind.h"

namespace usvtune {

// τ = c.
struct BiasDisturbance {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

// τ_i = A_i sin(ω_i t + φ_i) per DOF; eq. (36) is one of these plus a bias.
struct SinusoidDisturbance {
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // [N, N, N m]
  Eigen::Vector3d omega = Eigen::Vector3d::Ones();      // [rad/s]
  Eigen::Vector3d phase = Eigen::Vector3d::Zero();      // [rad]
};

// τ = d0 + d1 t + d2 t².
struct PolynomialDisturbance {
  Eigen::Vector3d d0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d d1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d d2 = Eigen::Vector3d::Zero();
};

using DisturbanceTerm = std::variant<BiasDisturbance, SinusoidDisturbance, PolynomialDisturbance,
                                     WindOptions, WaveOptions>;

class DisturbanceSum {
 public:
  // Sinusoid groups that Phasors can hold; more groups than this are
  // evaluated directly.
  static constexpr int kMaxPhasedGroups = 8;

  // sin(ω_g t) and cos(ω_g t) of every sinusoid group g at one time t.
  struct Phasors {
    std::array<double, kMaxPhasedGroups> sin, cos;
  };

  DisturbanceSum() = default;
  explicit DisturbanceSum(const std::vector<DisturbanceTerm>& terms);

  // τ_w at time t for heading ψ and body velocity ν.
  Eigen::Vector3d Evaluate(double t, double psi, const Eigen::Vector3d& nu_b) const {
    return Evaluate(t, std::cos(psi), std::sin(psi), nu_b, nullptr);
  }

  // Same, with cos ψ, sin ψ given and, when `phasors` is not null, the
  // sinusoids read from it (which must hold the phasors at t) instead of
  // calling sin/cos.
  Eigen::Vector3d Evaluate(double t, double cos_psi, double sin_psi, const Eigen::Vector3d& nu_b,
                           const Phasors* phasors) const {
    Eigen::Vector3d tau = TimeForce(t, phasors);
    for (const WindOptions& w : winds_) tau += WindForce(w, cos_psi, sin_psi, nu_b);
    for (const WaveTrain& w : waves_) tau += w.Force(t, cos_psi, sin_psi);
    return tau;
  }

  // Same, with what depends on t alone read from one stage of a
  // DisturbanceTable: the time-only force stage[0..2], then the elevation
  // of wave train w in stage[3 + w]. The same sums in the same order as
  // Evaluate, so the same bits.
  Eigen::Vector3d EvaluateTabulated(const double* stage, double cos_psi, double sin_psi,
                                    const Eigen::Vector3d& nu_b) const {
    Eigen::Vector3d tau(stage[0], stage[1], stage[2]);
    for (const WindOptions& w : winds_) tau += WindForce(w, cos_psi, sin_psi, nu_b);
    for (std::size_t j = 0; j < waves_.size(); ++j)
      tau += waves_[j].ForceFromElevation(stage[3 + j], cos_psi, sin_psi);
    return tau;
  }

  // The part of τ_w that depends on t alone (bias, polynomial, sinusoids),
  // the sinusoids from `phasors` when not null (see Evaluate).
  Eigen::Vector3d TimeForce(double t, const Phasors* phasors) const {
    Eigen::Vector3d tau = poly_d0_ + t * (poly_d1_ + t * poly_d2_);
    // A sin(ωt + φ) = (A cos φ) sin ωt + (A sin φ) cos ωt: one sin/cos
    // pair per distinct frequency, however many DOFs and terms share it.
    for (std::size_t g = 0; g < sines_.size(); ++g) {
      const SineGroup& grp = sines_[g];
      double sn, cs;
      if (phasors) {
        sn = phasors->sin[g];
        cs = phasors->cos[g];
      } else {
        sn = std::sin(grp.omega * t);
        cs = std::cos(grp.omega * t);
      }
      tau += sn * grp.sin_coeff + cs * grp.cos_coeff;
    }
    return tau;
  }

  // Whether anything depends on time (what a DisturbanceTable would hold
  // beyond a constant).
  bool time_dependent() const {
    return !sines_.empty() || !waves_.empty() || !poly_d1_.isZero(0.0) || !poly_d2_.isZero(0.0);
  }
  int wave_count() const { return static_cast<int>(waves_.size()); }
  const WaveTrain& wave(int j) const { return waves_[j]; }
  // The wind terms, in the order Evaluate adds them (before the waves).
  int wind_count() const { return static_cast<int>(winds_.size()); }
  const WindOptions& wind(int j) const { return winds_[j]; }

  // Whether Phasors can hold every group.
  bool phasable() const { return sines_.size() <= kMaxPhasedGroups; }

  // The phasors at time t: one sin/cos per group. At t = Δt they are the
  // rotation that Advance applies for a time step Δt.
  void FillPhasors(double t, Phasors* out) const {
    for (std::size_t g = 0; g < sines_.size(); ++g) {
      out->sin[g] = std::sin(sines_[g].omega * t);
      out->cos[g] = std::cos(sines_[g].omega * t);
    }
  }

  // The phasors at the RK4 stage times t0, t0 + h/2, t0 + h of one step
  // into stage[0..2]: the first carried from where the previous step ended
  // (stage[2] on entry) when `carried`, else exact at t0; the others by the
  // rotation `half_step` (FillPhasors at h/2). PlantStepper and
  // DisturbanceTable both fill their stages here, so that a tabulated step
  // and a direct one see the same phasors, hence the same bits.
  void FillStagePhasors(double t0, bool carried, const Phasors& half_step, Phasors stage[3]) const {
    if (carried) {
      stage[0] = stage[2];
    } else {
      FillPhasors(t0, &stage[0]);
    }
    Advance(stage[0], half_step, &stage[1]);
    Advance(stage[1], half_step, &stage[2]);
  }

  // The phasors at t + Δt from those at t (`from`) and the rotation `by`
  // (FillPhasors at Δt), by angle addition, sin(a + b) = sin a cos b +
  // cos a sin b and cos(a + b) = cos a cos b − sin a sin b: exact but for
  // ≤ 2 ε of rounding per call, and no sin/cos. `to` may be `from`.
  void Advance(const Phasors& from, const Phasors& by, Phasors* to) const {
    for (std::size_t g = 0; g < sines_.size(); ++g) {
      const double sn = from.sin[g], cs = from.cos[g];
      const double rs = by.sin[g], rc = by.cos[g];
      to->sin[g] = sn * rc + cs * rs;
      to->cos[g] = cs * rc - sn * rs;
    }
  }

 private:
  struct SineGroup {
    double omega;
    Eigen::Vector3d sin_coeff, cos_coeff;
  };
  Eigen::Vector3d poly_d0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d poly_d1_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d poly_d2_ = Eigen::Vector3d::Zero();
  std::vector<SineGroup> sines_;
  std::vector<WindOptions> winds_;
  std::vector<WaveTrain> waves_;
};

}  // namespace usvtune
