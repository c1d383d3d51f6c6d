// The lane helpers of the batched step (core/sim/lanes.h) and the lane path
// of the runtime's observer bank (runtime/eso_channels.h):
//   - LoadTransposed<D> puts record l's d-th double in lane l of out[d], at
//     every width and from unaligned records;
//   - EsoChannels on Lanes<K>, which skips the exact zeros of an upper
//     Hessenberg A_d, steps each lane to the bits of EsoChannels<double> on
//     that lane's parameters, for a Hessenberg A_d and for a full one (the
//     full loop), current and predictive form.
//
// Tolerance: none, equality of bits. LoadTransposed only moves doubles; the
// Hessenberg skip drops terms A_d(i, j) z_j that are exact zeros added to a
// sum that starts at +0, so each remaining operation is the scalar loop's
// on the same operands (lanes.h is lane-wise IEEE arithmetic).
#include "core/sim/lanes.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>

#include "runtime/eso_channels.h"

namespace usvtune {
namespace {

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

template <int K, int D>
void CheckLoadTransposed() {
  // Records at odd offsets (not 16- or 32-byte aligned) of one buffer, in
  // reverse lane order so that no lane's record follows the previous one's.
  double buffer[64];
  for (int i = 0; i < 64; ++i) buffer[i] = 0.5 + i;
  const double* p[K];
  for (int l = 0; l < K; ++l) p[l] = buffer + 1 + 7 * (K - 1 - l);
  Lanes<K> out[D];
  LoadTransposed<D>(p, out);
  for (int d = 0; d < D; ++d)
    for (int l = 0; l < K; ++l) EXPECT_EQ(out[d][l], p[l][d]) << "K " << K << " d " << d;
}

TEST(LanesTest, LoadTransposedPutsRecordLInLaneL) {
  CheckLoadTransposed<1, 3>();
  CheckLoadTransposed<1, 4>();
  CheckLoadTransposed<2, 3>();
  CheckLoadTransposed<2, 4>();
  CheckLoadTransposed<4, 3>();
  CheckLoadTransposed<4, 4>();
  CheckLoadTransposed<8, 3>();
  CheckLoadTransposed<8, 4>();
}

// Random observer parameters of n = N states, A_d upper Hessenberg or full.
template <int N>
runtime::ObserverParams<double> RandomObserver(std::mt19937* rng, bool hessenberg,
                                               runtime::ObserverForm form) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  runtime::ObserverParams<double> o;
  o.form = form;
  o.n = N;
  o.output_index = 0;
  o.p_index = 0;
  o.v_index = 1;
  o.f_index = 2;
  for (int i = 0; i < N; ++i) {
    o.Bd[i] = u(*rng);
    o.L[i] = 0.1 * u(*rng);
    for (int j = 0; j < N; ++j) o.Ad[i][j] = hessenberg && j + 1 < i ? 0.0 : 0.5 * u(*rng);
  }
  return o;
}

template <int K, int N>
void CheckLanesEqualScalar(bool hessenberg, runtime::ObserverForm form) {
  using L = Lanes<K>;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  runtime::ObserverParams<double> scalar[K][3];
  runtime::ObserverParams<L> lanes[3];
  for (int c = 0; c < 3; ++c) {
    for (int l = 0; l < K; ++l) scalar[l][c] = RandomObserver<N>(&rng, hessenberg, form);
    runtime::ObserverParams<L>& o = lanes[c];
    const runtime::ObserverParams<double>& o0 = scalar[0][c];
    o.form = o0.form;
    o.n = o0.n;
    o.output_index = o0.output_index;
    o.p_index = o0.p_index;
    o.v_index = o0.v_index;
    o.f_index = o0.f_index;
    for (int l = 0; l < K; ++l)
      for (int i = 0; i < N; ++i) {
        o.Bd[i].set(l, scalar[l][c].Bd[i]);
        o.L[i].set(l, scalar[l][c].L[i]);
        for (int j = 0; j < N; ++j) o.Ad[i][j].set(l, scalar[l][c].Ad[i][j]);
      }
  }
  runtime::EsoChannels<L, N> bank(lanes);
  runtime::EsoChannels<double, N> ref[K];
  for (int l = 0; l < K; ++l) ref[l] = runtime::EsoChannels<double, N>(scalar[l]);
  L y[3];
  for (int c = 0; c < 3; ++c)
    for (int l = 0; l < K; ++l) y[c].set(l, u(rng));
  bank.Reset(y);
  for (int l = 0; l < K; ++l) {
    const double y_l[3] = {y[0][l], y[1][l], y[2][l]};
    ref[l].Reset(y_l);
  }
  for (int step = 0; step < 50; ++step) {
    L uk[3], yk[3];
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < K; ++l) {
        uk[c].set(l, u(rng));
        yk[c].set(l, u(rng));
      }
    bank.Advance(uk, yk);
    bank.Correct(yk);
    for (int l = 0; l < K; ++l) {
      const double u_l[3] = {uk[0][l], uk[1][l], uk[2][l]};
      const double y_l[3] = {yk[0][l], yk[1][l], yk[2][l]};
      ref[l].Advance(u_l, y_l);
      ref[l].Correct(y_l);
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < N; ++i)
          ASSERT_EQ(Bits(bank.state(c, i)[l]), Bits(ref[l].state(c, i)))
              << "step " << step << " lane " << l << " channel " << c << " state " << i;
    }
  }
}

TEST(LanesTest, HessenbergObserverLanesGiveTheScalarBits) {
  for (runtime::ObserverForm form :
       {runtime::ObserverForm::kCurrent, runtime::ObserverForm::kPredictive}) {
    CheckLanesEqualScalar<kDefaultLanes, 3>(true, form);
    CheckLanesEqualScalar<kDefaultLanes, 6>(true, form);
    CheckLanesEqualScalar<2, 5>(true, form);
    CheckLanesEqualScalar<4, 10 - 1>(true, form);
  }
}

TEST(LanesTest, FullObserverLanesGiveTheScalarBits) {
  for (runtime::ObserverForm form :
       {runtime::ObserverForm::kCurrent, runtime::ObserverForm::kPredictive}) {
    CheckLanesEqualScalar<kDefaultLanes, 6>(false, form);
    CheckLanesEqualScalar<2, 4>(false, form);
  }
}

}  // namespace
}  // namespace usvtune
