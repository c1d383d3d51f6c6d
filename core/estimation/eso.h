// The running discrete ESO of the three channels (x, y, ψ), N states each
// (equations.md §8):
//
//   current    (Herbst):  z̄_k = A_d ẑ_{k−1} + B_d U_{k−1}
//                          ẑ_k = z̄_k + L_c (y_k − C z̄_k)
//   predictive:           ẑ_{k+1} = A_d ẑ_k + B_d U_k + L_p (y_k − C ẑ_k)
//
// with y the measured pose (or its trapezoid integral y_I for the
// N-variants). The arithmetic is the embeddable runtime's
// (runtime/eso_channels.h), which the closed loop runs; this is its Eigen
// face for the observer-only tests and tools, built from the Eigen design.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cassert>

#include "core/estimation/eso_design.h"
#include "runtime/eso_channels.h"

namespace usvtune {

static_assert(kMaxObserverStates == runtime::kMaxStates,
              "the design and the runtime must agree on the largest observer");

inline runtime::ObserverForm ToRuntime(ObserverForm form) {
  return form == ObserverForm::kCurrent ? runtime::ObserverForm::kCurrent
                                        : runtime::ObserverForm::kPredictive;
}

// SPEC §14's observer fields of one channel: A_d, B_d, L and the form copied
// from the design, C = e_0 (p_I for the N-variants, whose p, v, f follow at
// position_index = 1), the rest of the arrays zero.
inline runtime::ObserverParams<double> RuntimeObserverParams(const DiscreteEso<double>& d,
                                                             int position_index) {
  runtime::ObserverParams<double> o;
  o.form = ToRuntime(d.form);
  o.n = static_cast<int>(d.Ad.rows());
  assert(o.n >= 1 && o.n <= runtime::kMaxStates);
  for (int i = 0; i < o.n; ++i) {
    o.Bd[i] = d.Bd[i];
    o.L[i] = d.L[i];
    for (int j = 0; j < o.n; ++j) o.Ad[i][j] = d.Ad(i, j);
  }
  o.output_index = 0;
  o.p_index = position_index;
  o.v_index = position_index + 1;
  o.f_index = position_index + 2;
  o.integral = position_index == 1;
  return o;
}

template <int N>
class EsoBank {
 public:
  // `designs[i]` is the discrete design of channel i; all are of size N.
  EsoBank(const std::array<DiscreteEso<double>, 3>& designs, int position_index)
      : eso_(Params(designs, position_index)) {}

  // ẑ_0 = [y_0, 0, …] (N-variants: [0, y_0, 0, …]); no correction (equations.md §8).
  void Reset(const Eigen::Vector3d& y0) { eso_.Reset(y0.data()); }

  bool is_current() const { return eso_.is_current(0); }

  // Current form, step 2: measurement update with y_obs,k.
  void Correct(const Eigen::Vector3d& y_obs) { eso_.Correct(y_obs.data()); }

  // Step 5: time update with the applied virtual input U_k; the predictive
  // form also corrects with y_obs,k here.
  void Advance(const Eigen::Vector3d& u_applied, const Eigen::Vector3d& y_obs) {
    eso_.Advance(u_applied.data(), y_obs.data());
  }

  double position(int i) const { return eso_.position(i); }
  double velocity(int i) const { return eso_.velocity(i); }
  double disturbance(int i) const { return eso_.disturbance(i); }

 private:
  using Channels = runtime::EsoChannels<double, N>;
  static Channels Params(const std::array<DiscreteEso<double>, 3>& designs, int position_index) {
    runtime::ObserverParams<double> o[3];
    for (int i = 0; i < 3; ++i) {
      assert(designs[i].Ad.rows() == N);
      o[i] = RuntimeObserverParams(designs[i], position_index);
    }
    return Channels(o);
  }
  Channels eso_;
};

}  // namespace usvtune
