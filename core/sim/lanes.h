// K doubles stepped together: the arithmetic type of the batched simulator
// (core/sim/batch_simulator.h, issue 12 point 2), over GCC vector extensions
// (no dependency). Every operation is the lane-wise IEEE operation of
// double, in the same order as the scalar code it replaces, so lane l of a
// lane computation gives the bits the scalar computation gives on lane l's
// inputs (equations.md §9.6).
//
// kDefaultLanes: 4 where the compiler may use AVX (256-bit registers), else
// 2 (SSE2, the x86-64 baseline). The native build hides __AVX__ from Eigen
// (CMakeLists.txt, USVTUNE_NATIVE) and defines USVTUNE_AVX_LANES instead;
// __AVX__ still counts for a build of these headers with -mavx.
// Comparisons give a LaneMask; Select, AnyTrue (runtime/real_ops.h's names)
// and abs, sqrt, min, max are found by argument-dependent lookup, so the
// runtime's generic code and the vessel model's templates run on Lanes
// unchanged. Eigen sees Lanes as a scalar type through NumTraits (below), as
// it sees ceres::Jet.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#if !defined(USVTUNE_AVX_LANES) && defined(__AVX__)
#define USVTUNE_AVX_LANES 1
#endif

namespace usvtune {

#if defined(USVTUNE_AVX_LANES)
inline constexpr int kDefaultLanes = 4;
#else
inline constexpr int kDefaultLanes = 2;
#endif

namespace lanes_detail {
// The vector types by size. GCC ignores vector_size on a type whose size
// depends on a template parameter, hence one explicit specialization each.
template <int K>
struct Vec;
template <>
struct Vec<1> {
  typedef double D __attribute__((vector_size(8)));
  typedef std::int64_t I __attribute__((vector_size(8)));
};
template <>
struct Vec<2> {
  typedef double D __attribute__((vector_size(16)));
  typedef std::int64_t I __attribute__((vector_size(16)));
};
template <>
struct Vec<4> {
  typedef double D __attribute__((vector_size(32)));
  typedef std::int64_t I __attribute__((vector_size(32)));
};
template <>
struct Vec<8> {
  typedef double D __attribute__((vector_size(64)));
  typedef std::int64_t I __attribute__((vector_size(64)));
};
}  // namespace lanes_detail

template <int K>
struct LaneMask {
  using V = typename lanes_detail::Vec<K>::I;
  V m;  // all ones where true, zero where false

  friend LaneMask operator|(LaneMask a, LaneMask b) { return {a.m | b.m}; }
  friend LaneMask operator&(LaneMask a, LaneMask b) { return {a.m & b.m}; }
  friend LaneMask operator!(LaneMask a) { return {~a.m}; }
  bool operator[](int i) const { return m[i] != 0; }
  // One test of the whole register where the ISA has it (vptest, movmskpd),
  // not K extractions and branches: the step asks this at every stage.
  friend bool AnyTrue(LaneMask a) {
#if defined(USVTUNE_AVX_LANES)
    if constexpr (K == 4) {
      const __m256i m = reinterpret_cast<__m256i>(a.m);
      return !_mm256_testz_si256(m, m);
    }
#endif
#if defined(__SSE2__)
    if constexpr (K == 2) return _mm_movemask_pd(reinterpret_cast<__m128d>(a.m)) != 0;
#endif
    for (int i = 0; i < K; ++i)
      if (a.m[i]) return true;
    return false;
  }
  friend bool AllTrue(LaneMask a) { return !AnyTrue(!a); }
  static LaneMask Of(bool b) { return {V{} + (b ? std::int64_t{-1} : std::int64_t{0})}; }
};

template <int K>
struct Lanes {
  static_assert(K == 1 || K == 2 || K == 4 || K == 8, "K must be 1, 2, 4 or 8");
  using V = typename lanes_detail::Vec<K>::D;
  using Mask = LaneMask<K>;
  static constexpr int kSize = K;
  V v;

  Lanes() : v(V{}) {}
  // x − 0 rather than 0 + x: the same x in every lane, −0 included (0 + −0
  // is +0, and a lane would lose the sign a scalar −0 keeps), and a pure
  // broadcast (x − 0 = x folds; x + 0 does not).
  Lanes(double x) : v(x - V{}) {}  // NOLINT: implicit broadcast, as Real(0) needs
  explicit Lanes(V x) : v(x) {}

  double operator[](int i) const { return v[i]; }
  void set(int i, double x) { v[i] = x; }

  friend Lanes operator+(Lanes a, Lanes b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(Lanes a, Lanes b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(Lanes a, Lanes b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(Lanes a, Lanes b) { return Lanes(a.v / b.v); }
  friend Lanes operator-(Lanes a) { return Lanes(-a.v); }
  Lanes& operator+=(Lanes b) { return v += b.v, *this; }
  Lanes& operator-=(Lanes b) { return v -= b.v, *this; }
  Lanes& operator*=(Lanes b) { return v *= b.v, *this; }
  Lanes& operator/=(Lanes b) { return v /= b.v, *this; }

  friend Mask operator<(Lanes a, Lanes b) { return {a.v < b.v}; }
  friend Mask operator<=(Lanes a, Lanes b) { return {a.v <= b.v}; }
  friend Mask operator>(Lanes a, Lanes b) { return {a.v > b.v}; }
  friend Mask operator>=(Lanes a, Lanes b) { return {a.v >= b.v}; }
  friend Mask operator==(Lanes a, Lanes b) { return {a.v == b.v}; }
  friend Mask operator!=(Lanes a, Lanes b) { return {a.v != b.v}; }

  // m ? a : b per lane.
  friend Lanes Select(Mask m, Lanes a, Lanes b) { return Lanes(m.m ? a.v : b.v); }
  // |x| as std::abs does it: the sign bit cleared (−0 → +0, NaN stays NaN).
  friend Lanes abs(Lanes a) {
    using I = typename Mask::V;
    return Lanes(reinterpret_cast<V>(reinterpret_cast<I>(a.v) & (I{} + INT64_MAX)));
  }
  // IEEE sqrt per lane (correctly rounded, so the bits of std::sqrt).
  friend Lanes sqrt(Lanes a) {
    for (int i = 0; i < K; ++i) a.v[i] = std::sqrt(a.v[i]);
    return a;
  }
  // std::min / std::max semantics: the first argument unless the second is
  // strictly smaller / larger.
  friend Lanes min(Lanes a, Lanes b) { return Select(b < a, b, a); }
  friend Lanes max(Lanes a, Lanes b) { return Select(a < b, b, a); }
};

// The first doubles of K records, one per lane, as lane vectors:
// out[d][l] = p[l][d] for d < D (D = 3 or 4; each p[l] must hold D readable
// doubles). With AVX at K = 4 (SSE2 at K = 2) by vector loads and a
// transpose instead of D K scalar loads and inserts: the batched plant reads
// each lane's disturbance table record this way at every RK4 stage. Pure data
// movement, so the values are the records' bits.
template <int D, int K>
inline void LoadTransposed(const double* const (&p)[K], Lanes<K> (&out)[D]) {
  static_assert(D == 3 || D == 4, "D must be 3 or 4");
#if defined(USVTUNE_AVX_LANES)
  if constexpr (K == 4) {
    if constexpr (D == 4) {
      const __m256d r0 = _mm256_loadu_pd(p[0]), r1 = _mm256_loadu_pd(p[1]);
      const __m256d r2 = _mm256_loadu_pd(p[2]), r3 = _mm256_loadu_pd(p[3]);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      out[0].v = reinterpret_cast<typename Lanes<K>::V>(_mm256_permute2f128_pd(t0, t2, 0x20));
      out[1].v = reinterpret_cast<typename Lanes<K>::V>(_mm256_permute2f128_pd(t1, t3, 0x20));
      out[2].v = reinterpret_cast<typename Lanes<K>::V>(_mm256_permute2f128_pd(t0, t2, 0x31));
      out[3].v = reinterpret_cast<typename Lanes<K>::V>(_mm256_permute2f128_pd(t1, t3, 0x31));
    } else {
      // [x0 x1] of lanes 0 | 2 and 1 | 3, then x2 lane by lane.
      const __m256d y02 =
          _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[0])), _mm_loadu_pd(p[2]), 1);
      const __m256d y13 =
          _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[1])), _mm_loadu_pd(p[3]), 1);
      out[0].v = reinterpret_cast<typename Lanes<K>::V>(_mm256_unpacklo_pd(y02, y13));
      out[1].v = reinterpret_cast<typename Lanes<K>::V>(_mm256_unpackhi_pd(y02, y13));
      out[2].v =
          reinterpret_cast<typename Lanes<K>::V>(_mm256_set_pd(p[3][2], p[2][2], p[1][2], p[0][2]));
    }
    return;
  }
#endif
#if defined(__SSE2__)
  if constexpr (K == 2) {
    for (int d = 0; d + 1 < D; d += 2) {
      const __m128d r0 = _mm_loadu_pd(p[0] + d), r1 = _mm_loadu_pd(p[1] + d);
      out[d].v = reinterpret_cast<typename Lanes<K>::V>(_mm_unpacklo_pd(r0, r1));
      out[d + 1].v = reinterpret_cast<typename Lanes<K>::V>(_mm_unpackhi_pd(r0, r1));
    }
    if constexpr (D == 3)
      out[2].v = reinterpret_cast<typename Lanes<K>::V>(_mm_set_pd(p[1][2], p[0][2]));
    return;
  }
#endif
  for (int d = 0; d < D; ++d)
    for (int l = 0; l < K; ++l) out[d].set(l, p[l][d]);
}

// Whether every lane is finite (no NaN, no ±∞).
template <int K>
LaneMask<K> IsFinite(Lanes<K> a) {
  return abs(a) <= Lanes<K>(std::numeric_limits<double>::max());
}

}  // namespace usvtune

// The runtime's MakeActuatorMap asks for ∞ of its Real.
template <int K>
class std::numeric_limits<usvtune::Lanes<K>> : public std::numeric_limits<double> {
 public:
  static usvtune::Lanes<K> infinity() { return std::numeric_limits<double>::infinity(); }
  static usvtune::Lanes<K> quiet_NaN() { return std::numeric_limits<double>::quiet_NaN(); }
  static usvtune::Lanes<K> max() { return std::numeric_limits<double>::max(); }
  static usvtune::Lanes<K> lowest() { return std::numeric_limits<double>::lowest(); }
  static usvtune::Lanes<K> epsilon() { return std::numeric_limits<double>::epsilon(); }
};

namespace Eigen {
template <int K>
struct NumTraits<usvtune::Lanes<K>> : GenericNumTraits<double> {
  using Real = usvtune::Lanes<K>;
  using NonInteger = usvtune::Lanes<K>;
  using Nested = usvtune::Lanes<K>;
  using Literal = usvtune::Lanes<K>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = K,
    AddCost = K,
    MulCost = K
  };
  static Real epsilon() { return NumTraits<double>::epsilon(); }
  static Real dummy_precision() { return NumTraits<double>::dummy_precision(); }
  static Real highest() { return NumTraits<double>::highest(); }
  static Real lowest() { return NumTraits<double>::lowest(); }
  static int digits10() { return NumTraits<double>::digits10(); }
};
}  // namespace Eigen
