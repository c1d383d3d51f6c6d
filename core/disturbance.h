// Environmental disturbance τ_w(t, η, ν): a sum of body-frame generalized
// forces (SPEC §2). Each term is a plain spec; DisturbanceSum compiles a list
// of them once into a form whose evaluation allocates nothing and makes no
// virtual call (it runs at every RK4 stage).
#pragma once

#include <Eigen/Core>
#include <variant>
#include <vector>

#include "core/waves.h"
#include "core/wind.h"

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

using DisturbanceTerm = std::variant<BiasDisturbance, SinusoidDisturbance,
                                     PolynomialDisturbance, WindOptions, WaveOptions>;

class DisturbanceSum {
 public:
  DisturbanceSum() = default;
  explicit DisturbanceSum(const std::vector<DisturbanceTerm>& terms);

  // τ_w at time t for heading ψ and body velocity ν.
  Eigen::Vector3d Evaluate(double t, double psi, const Eigen::Vector3d& nu_b) const {
    Eigen::Vector3d tau = poly_d0_ + t * (poly_d1_ + t * poly_d2_);
    // A sin(ωt + φ) = (A cos φ) sin ωt + (A sin φ) cos ωt: one sin/cos
    // pair per distinct frequency, however many DOFs and terms share it.
    for (const SineGroup& g : sines_) {
      const double s = std::sin(g.omega * t), c = std::cos(g.omega * t);
      tau += s * g.sin_coeff + c * g.cos_coeff;
    }
    for (const WindOptions& w : winds_) tau += WindForce(w, psi, nu_b);
    for (const WaveTrain& w : waves_) tau += w.Force(t, psi);
    return tau;
  }

  bool empty() const { return is_empty_; }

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
  bool is_empty_ = true;
};

}  // namespace usvtune
