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
  // Sinusoid groups whose phasors the RK4 stages can share; more groups
  // than this are evaluated directly.
  static constexpr int kMaxPhasedGroups = 8;

  // sin(ω_g t) and cos(ω_g t) of every group at the RK4 stage times
  // t0, t0 + h/2 and t0 + h of one step; slot 3 holds t0 + h again, kept
  // apart so that a step can start from the previous step's end in place.
  struct StagePhasors {
    std::array<std::array<double, kMaxPhasedGroups>, 4> sin, cos;
  };

  DisturbanceSum() = default;
  explicit DisturbanceSum(const std::vector<DisturbanceTerm>& terms);

  // τ_w at time t for heading ψ and body velocity ν.
  Eigen::Vector3d Evaluate(double t, double psi, const Eigen::Vector3d& nu_b) const {
    return Evaluate(t, std::cos(psi), std::sin(psi), nu_b, nullptr, 0);
  }

  // Same, with cos ψ, sin ψ given and, when `phasors` is not null, the
  // sinusoids read from stage `stage` of it instead of calling sin/cos.
  Eigen::Vector3d Evaluate(double t, double cos_psi, double sin_psi, const Eigen::Vector3d& nu_b,
                           const StagePhasors* phasors, int stage) const {
    Eigen::Vector3d tau = poly_d0_ + t * (poly_d1_ + t * poly_d2_);
    // A sin(ωt + φ) = (A cos φ) sin ωt + (A sin φ) cos ωt: one sin/cos
    // pair per distinct frequency, however many DOFs and terms share it.
    for (std::size_t g = 0; g < sines_.size(); ++g) {
      const SineGroup& grp = sines_[g];
      double sn, cs;
      if (phasors) {
        sn = phasors->sin[stage][g];
        cs = phasors->cos[stage][g];
      } else {
        sn = std::sin(grp.omega * t);
        cs = std::cos(grp.omega * t);
      }
      tau += sn * grp.sin_coeff + cs * grp.cos_coeff;
    }
    for (const WindOptions& w : winds_) tau += WindForce(w, cos_psi, sin_psi, nu_b);
    for (const WaveTrain& w : waves_) tau += w.Force(t, cos_psi, sin_psi);
    return tau;
  }

  // Whether StagePhasors can hold every group.
  bool phasable() const { return sines_.size() <= kMaxPhasedGroups; }

  // Phasors for one RK4 step from t0 of length h: one sin/cos per group at
  // t0 (or, when `previous` is given, the last stage of the step that ended
  // at t0), then rotations by ωh/2 (angle addition) for the later stages.
  void FillStagePhasors(double t0, double h, StagePhasors* out,
                        const StagePhasors* previous = nullptr) const {
    for (std::size_t g = 0; g < sines_.size(); ++g) {
      const SineGroup& grp = sines_[g];
      double sn, cs;
      if (previous) {
        sn = previous->sin[3][g];
        cs = previous->cos[3][g];
      } else {
        sn = std::sin(grp.omega * t0);
        cs = std::cos(grp.omega * t0);
      }
      double rs, rc;
      if (h == half_step_cache_h_) {
        rs = grp.half_sin;
        rc = grp.half_cos;
      } else {
        rs = std::sin(0.5 * grp.omega * h);
        rc = std::cos(0.5 * grp.omega * h);
      }
      for (int stage = 0; stage < 3; ++stage) {
        out->sin[stage][g] = sn;
        out->cos[stage][g] = cs;
        const double s2 = sn * rc + cs * rs;
        cs = cs * rc - sn * rs;
        sn = s2;
      }
      out->sin[3][g] = out->sin[2][g];
      out->cos[3][g] = out->cos[2][g];
    }
  }

  // Caches the half-step rotations for steps of length h.
  void PrepareStep(double h) {
    half_step_cache_h_ = h;
    for (SineGroup& g : sines_) {
      g.half_sin = std::sin(0.5 * g.omega * h);
      g.half_cos = std::cos(0.5 * g.omega * h);
    }
  }

 private:
  struct SineGroup {
    double omega;
    Eigen::Vector3d sin_coeff, cos_coeff;
    double half_sin = 0.0, half_cos = 1.0;
  };
  Eigen::Vector3d poly_d0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d poly_d1_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d poly_d2_ = Eigen::Vector3d::Zero();
  std::vector<SineGroup> sines_;
  std::vector<WindOptions> winds_;
  std::vector<WaveTrain> waves_;
  double half_step_cache_h_ = -1.0;
};

}  // namespace usvtune
