// The running discrete ESO, three channels (x, y, ψ) of N states each,
// with fixed-size matrices: no allocation and no virtual call per step.
//
//   current    (Herbst):  z̄_k = A_d ẑ_{k−1} + B_d U_{k−1}
//                          ẑ_k = z̄_k + L_c (y_k − C z̄_k)
//   predictive:           ẑ_{k+1} = A_d ẑ_k + B_d U_k + L_p (y_k − C ẑ_k)
//
// equations.md §8, with y the measured pose (or its trapezoid integral y_I for the
// N-variants). The channels' states are the columns of one N × 3 matrix Z.
// When the channels share one model (the usual case: same ωd everywhere,
// only ω0 differs, and ω0 enters only L), the time update is the single
// product A_d Z, which vectorizes far better than three A_d z products.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cassert>

#include "core/estimation/eso_design.h"

namespace usvtune {

template <int N>
class EsoBank {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;
  using Block = Eigen::Matrix<double, N, 3>;

  // `designs[i]` is the discrete design of channel i; all are of size N and
  // of one form.
  EsoBank(const std::array<DiscreteEso<double>, 3>& designs, int position_index)
      : ip_(position_index), current_(designs[0].form == ObserverForm::kCurrent) {
    shared_ = true;
    for (int i = 0; i < 3; ++i) {
      assert(designs[i].Ad.rows() == N);
      Ad_[i] = designs[i].Ad;
      Bd_.col(i) = designs[i].Bd;
      L_.col(i) = designs[i].L;
      shared_ = shared_ && designs[i].Ad == designs[0].Ad && designs[i].Bd == designs[0].Bd;
    }
    Z_.setZero();
  }

  // ẑ_0 = [y_0, 0, …] (N-variants: [0, y_0, 0, …]); no correction (equations.md §8).
  void Reset(const Eigen::Vector3d& y0) {
    Z_.setZero();
    Z_.row(ip_) = y0.transpose();
  }

  bool is_current() const { return current_; }

  // Current form, step 2: measurement update with y_obs,k.
  void Correct(const Eigen::Vector3d& y_obs) {
    const Eigen::RowVector3d innovation = y_obs.transpose() - Z_.row(0);
    Z_ += L_ * innovation.asDiagonal();
  }

  // Step 5: time update with the applied virtual input U_k; the predictive
  // form also corrects with y_obs,k here (innovation taken before the update).
  void Advance(const Eigen::Vector3d& u_applied, const Eigen::Vector3d& y_obs) {
    const Eigen::RowVector3d innovation = y_obs.transpose() - Z_.row(0);
    Block next;
    if (shared_) {
      next.noalias() = Ad_[0] * Z_;
    } else {
      for (int i = 0; i < 3; ++i) next.col(i).noalias() = Ad_[i] * Z_.col(i);
    }
    next.noalias() += Bd_ * u_applied.asDiagonal();
    if (!current_) next.noalias() += L_ * innovation.asDiagonal();
    Z_ = next;
  }

  double position(int i) const { return Z_(ip_, i); }
  double velocity(int i) const { return Z_(ip_ + 1, i); }
  double disturbance(int i) const { return Z_(ip_ + 2, i); }

 private:
  std::array<Mat, 3> Ad_;
  Block Bd_, L_, Z_;
  int ip_;
  bool current_;
  bool shared_;

 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace usvtune
