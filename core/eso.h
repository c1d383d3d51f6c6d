// The running discrete ESO, three channels (x, y, ψ) of N states each,
// with fixed-size matrices: no allocation and no virtual call per step.
//
//   current    (Herbst):  z̄_k = A_d ẑ_{k−1} + B_d U_{k−1}
//                          ẑ_k = z̄_k + L_c (y_k − C z̄_k)
//   predictive:           ẑ_{k+1} = A_d ẑ_k + B_d U_k + L_p (y_k − C ẑ_k)
//
// SPEC §6, with y the measured pose (or its trapezoid integral y_I for the
// N-variants).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cassert>

#include "core/eso_design.h"

namespace usvtune {

template <int N>
class EsoBank {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  // `designs[i]` is the discrete design of channel i; all are of size N and
  // of one form.
  EsoBank(const std::array<DiscreteEso<double>, 3>& designs, int position_index)
      : ip_(position_index), current_(designs[0].form == ObserverForm::kCurrent) {
    for (int i = 0; i < 3; ++i) {
      assert(designs[i].Ad.rows() == N);
      ch_[i].Ad = designs[i].Ad;
      ch_[i].Bd = designs[i].Bd;
      ch_[i].L = designs[i].L;
      ch_[i].z.setZero();
    }
  }

  // ẑ_0 = [y_0, 0, …] (N-variants: [0, y_0, 0, …]); no correction (SPEC §6).
  void Reset(const Eigen::Vector3d& y0) {
    for (int i = 0; i < 3; ++i) {
      ch_[i].z.setZero();
      ch_[i].z[ip_] = y0[i];
    }
  }

  bool is_current() const { return current_; }

  // Current form, step 2: measurement update with y_obs,k.
  void Correct(const Eigen::Vector3d& y_obs) {
    for (int i = 0; i < 3; ++i) {
      Channel& c = ch_[i];
      c.z += c.L * (y_obs[i] - c.z[0]);
    }
  }

  // Step 5: time update with the applied virtual input U_k; the predictive
  // form also corrects with y_obs,k here.
  void Advance(const Eigen::Vector3d& u_applied, const Eigen::Vector3d& y_obs) {
    for (int i = 0; i < 3; ++i) {
      Channel& c = ch_[i];
      const double innovation = y_obs[i] - c.z[0];
      Vec next = c.Ad * c.z + c.Bd * u_applied[i];
      if (!current_) next += c.L * innovation;
      c.z = next;
    }
  }

  double position(int i) const { return ch_[i].z[ip_]; }
  double velocity(int i) const { return ch_[i].z[ip_ + 1]; }
  double disturbance(int i) const { return ch_[i].z[ip_ + 2]; }
  const Vec& state(int i) const { return ch_[i].z; }

 private:
  struct Channel {
    Mat Ad;
    Vec Bd, L, z;
  };
  std::array<Channel, 3> ch_;
  int ip_;
  bool current_;

 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace usvtune
