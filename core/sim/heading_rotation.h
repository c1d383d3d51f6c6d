// cos and sin of ψ0 + δ from those of ψ0 for a small δ (equations.md §9.1,
// "Code choice"): the Taylor series of sin δ and cos δ to δ⁷ and δ⁸, whose
// truncation is below 1e-18 for |δ| < 1e-2, then the angle addition. One
// formula for the scalar plant (PlantStepper) and its lanes (BatchSimulator),
// so that both give the same bits; T is double or Lanes<K>. Always inlined:
// it runs at every RK4 stage, and an out-of-line call on Lanes<K> passes its
// vectors through memory (14 % of the batched step as a call, RESULTS.md).
#pragma once

namespace usvtune {

// Valid (to full double precision) for |δ| < kSmallHeadingStep.
constexpr double kSmallHeadingStep = 1e-2;

template <typename T>
__attribute__((always_inline)) inline void RotateBySmallAngle(const T& c0, const T& s0,
                                                              const T& delta, T* c, T* s) {
  constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0;
  constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
  const T d2 = delta * delta;
  const T sd = delta * (1.0 - d2 * k6 * (1.0 - d2 * k20 * (1.0 - d2 * k42)));
  const T cd = 1.0 - 0.5 * d2 * (1.0 - d2 * k12 * (1.0 - d2 * k30 * (1.0 - d2 * k56)));
  *c = c0 * cd - s0 * sd;
  *s = s0 * cd + c0 * sd;
}

}  // namespace usvtune
