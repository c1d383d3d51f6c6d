// The running discrete ESO of the three channels, SPEC §6, in fixed-capacity
// arrays: no allocation, no virtual call, no exception.
//
//   current    (Herbst):  z̄_k = A_d ẑ_k−1 + B_d U_k−1,  ẑ_k = z̄_k + L_c (y_k − C z̄_k)
//   predictive:           ẑ_k+1 = A_d ẑ_k + B_d U_k + L_p (y_k − C ẑ_k)
//
// y is the measured position, or its trapezoid integral y_I for the
// integral variants (the caller integrates: AdrcController does).
//
// Capacity: the compile-time size of the arrays. A design of n < Capacity
// states is zero-padded (ValidateParams checks A_d, B_d and L vanish outside
// n), so the padded states stay exactly zero and the loops may run over the
// whole capacity: with Capacity = n (what the simulator instantiates) the
// compiler sees fixed trip counts and unrolls them. At the default capacity
// the loops stop at n instead, so that a small design in a generic build
// pays for its n only.
#pragma once

#include <type_traits>

#include "runtime/adrc_params.h"
#include "runtime/real_ops.h"

namespace usvtune {
namespace runtime {

template <typename Real, int Capacity = kMaxStates>
class EsoChannels {
  static_assert(Capacity >= 1 && Capacity <= kMaxStates, "Capacity must be in 1 … kMaxStates");

 public:
  EsoChannels() = default;
  // The parameters must satisfy ValidateParams and n ≤ Capacity.
  explicit EsoChannels(const ObserverParams<Real> (&p)[kChannels]) {
    for (int c = 0; c < kChannels; ++c) {
      Channel& ch = ch_[c];
      const ObserverParams<Real>& o = p[c];
      ch.n = o.n;
      ch.current = o.form == ObserverForm::kCurrent;
      ch.out = o.output_index;
      ch.ip = o.p_index;
      ch.iv = o.v_index;
      ch.jf = o.f_index;
      for (int i = 0; i < Capacity; ++i) {
        ch.Bd[i] = o.Bd[i];
        ch.L[i] = o.L[i];
        ch.z[i] = Real(0);
        for (int j = 0; j < Capacity; ++j) ch.Ad_cols[j][i] = o.Ad[i][j];
      }
      // A_d = e^{A Ts} of a chain of integrators with 2 × 2 harmonic blocks
      // (SPEC §6) is upper Hessenberg: zero below the subdiagonal. Checked
      // on the values (every lane of a lane type), not assumed.
      ch.hessenberg = true;
      for (int i = 0; i < Capacity; ++i)
        for (int j = 0; j + 1 < i; ++j) ch.hessenberg &= !AnyTrue(o.Ad[i][j] != Real(0));
    }
  }

  // ẑ_0: p̂ = y_0 and every other state zero (N-variants: p_I = 0 too); no
  // correction at k = 0 (SPEC §6, step 2).
  void Reset(const Real y0[kChannels]) {
    for (int c = 0; c < kChannels; ++c) {
      for (int i = 0; i < Capacity; ++i) ch_[c].z[i] = Real(0);
      ch_[c].z[ch_[c].ip] = y0[c];
    }
  }

  // Step 2, measurement update of the current-form channels with y_obs,k.
  void Correct(const Real y_obs[kChannels]) {
    for (int c = 0; c < kChannels; ++c) {
      Channel& ch = ch_[c];
      if (!ch.current) continue;
      const Real innovation = y_obs[c] - ch.z[ch.out];
      for (int i = 0; i < Bound(ch); ++i) ch.z[i] += ch.L[i] * innovation;
    }
  }

  // Step 5, time update with the applied virtual input U_k; the predictive
  // channels also correct with y_obs,k (innovation taken before the update).
  void Advance(const Real u_applied[kChannels], const Real y_obs[kChannels]) {
    for (int c = 0; c < kChannels; ++c) {
      Channel& ch = ch_[c];
      const Real innovation = y_obs[c] - ch.z[ch.out];
      // Column by column (axpy over i, which vectorizes) rather than row
      // dot products; each next[i] still sums Ad(i, j) z_j in ascending j.
      Real next[Capacity];
      for (int i = 0; i < Bound(ch); ++i) next[i] = Real(0);
      if (kHessenbergColumns && ch.hessenberg) {
        AddHessenbergColumns<0>(ch, next);
      } else {
        for (int j = 0; j < Bound(ch); ++j) {
          const Real zj = ch.z[j];
          for (int i = 0; i < Bound(ch); ++i) next[i] += ch.Ad_cols[j][i] * zj;
        }
      }
      for (int i = 0; i < Bound(ch); ++i) {
        next[i] += ch.Bd[i] * u_applied[c];
        if (!ch.current) next[i] += ch.L[i] * innovation;
      }
      for (int i = 0; i < Bound(ch); ++i) ch.z[i] = next[i];
    }
  }

  bool is_current(int c) const { return ch_[c].current; }
  int states(int c) const { return ch_[c].n; }
  Real state(int c, int i) const { return ch_[c].z[i]; }
  Real position(int c) const { return ch_[c].z[ch_[c].ip]; }
  Real velocity(int c) const { return ch_[c].z[ch_[c].iv]; }
  Real disturbance(int c) const { return ch_[c].z[ch_[c].jf]; }

 private:
  struct Channel {
    Real Ad_cols[Capacity][Capacity]{};  // Ad_cols[j][i] = A_d(i, j)
    Real Bd[Capacity]{};
    Real L[Capacity]{};
    Real z[Capacity]{};
    int n = 1, out = 0, ip = 0, iv = 0, jf = 0;
    bool current = true;
    bool hessenberg = false;  // A_d(i, j) = 0 for j < i − 1 (see the constructor)
  };
  // On a lane type (core/sim/lanes.h), where each Real operation is already
  // a vector, with the compile-time capacity: the column loop of Advance
  // without the terms A_d(i, j) z_j, j < i − 1, of an upper Hessenberg A_d.
  // They are exact zeros, each adding ±0 to a sum that starts at +0, which
  // leaves it unchanged (for finite z): the full loop's bits. A scalar Real
  // keeps the full loop, which vectorizes over i.
  static constexpr bool kHessenbergColumns =
      !std::is_floating_point<Real>::value && Capacity < kMaxStates;
  // Columns J … Capacity − 1, each over rows 0 … min(J + 1, Capacity − 1),
  // the bounds constants (one instantiation per column).
  template <int J>
  static void AddHessenbergColumns(const Channel& ch, Real (&next)[Capacity]) {
    if constexpr (J < Capacity) {
      constexpr int kRows = J + 2 < Capacity ? J + 2 : Capacity;
      const Real zj = ch.z[J];
      for (int i = 0; i < kRows; ++i) next[i] += ch.Ad_cols[J][i] * zj;
      AddHessenbergColumns<J + 1>(ch, next);
    }
  }
  // A compile-time trip count below the full capacity (see the file comment).
  static int Bound(const Channel& ch) { return Capacity < kMaxStates ? Capacity : ch.n; }

  Channel ch_[kChannels];
};

}  // namespace runtime
}  // namespace usvtune
