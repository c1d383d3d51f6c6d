// Everything the embedded ADRC needs, per channel, and nothing it would have
// to recompute (SPEC §14, docs/runtime.md): the designed discrete observer
// (A_d, B_d, L, form, which state is measured and which are p̂, v̂, f̂), the
// law's gains, the nominal mass of the mapping, the actuator limits, and the
// controller period. Plain C++17, no allocation, no Eigen: what core/ designs
// with Eigen is copied in here once (core/sim/runtime_params.h), and what a
// firmware build compiles is this same struct.
#pragma once

namespace usvtune {
namespace runtime {

// Largest observer the fixed-capacity runtime holds (GESO up to m = 7, HESO
// up to three harmonics with p_I); core/estimation/eso.h checks that it agrees
// with the design's kMaxObserverStates.
constexpr int kMaxStates = 10;
constexpr int kChannels = 3;  // x, y, ψ

enum class ObserverForm { kCurrent, kPredictive };
enum class InputMapping { kRotated, kDiagonal };

// One channel's discrete ESO (SPEC §6):
//   current:    z̄_k = A_d ẑ_k−1 + B_d U_k−1,  ẑ_k = z̄_k + L (y_k − C z̄_k)
//   predictive: ẑ_k+1 = A_d ẑ_k + B_d U_k + L (y_k − C ẑ_k)
// with C the row picking state `output_index` and y the measured position,
// or its trapezoid integral y_I for the integral (N-) variants.
template <typename Real>
struct ObserverParams {
  ObserverForm form = ObserverForm::kCurrent;
  int n = 3;                          // number of states, 1 … kMaxStates
  Real Ad[kMaxStates][kMaxStates]{};  // e^{A Ts}, row-major, top-left n × n used
  Real Bd[kMaxStates]{};              // ∫₀^Ts e^{As} ds B b0
  Real L[kMaxStates]{};               // L_c (current) or L_p (predictive)
  int output_index = 0;               // C = e_output_index (p_I for N-variants, p otherwise)
  int p_index = 0;                    // p̂ = z[p_index]; ẑ_0 holds y_0 there
  int v_index = 1;                    // v̂
  int f_index = 2;                    // f̂ [channel units/s²]
  bool integral = false;              // N-variant: the observer is fed y_I = ∫ y dt
};

// One channel: observer, law (SPEC §5), mapping mass and actuator limits
// (SPEC §5, §10).
template <typename Real>
struct ChannelParams {
  ObserverParams<Real> observer;
  Real kp = Real(4);            // ωc² [1/s²]
  Real kd = Real(4);            // 2 ωc [1/s]
  Real b0 = Real(1);            // input gain of ÿ = f + b0 U
  bool feedforward = true;      // add r̈ and ṙ to the law (false: the paper's bare PD)
  Real mass = Real(1);          // nominal m̂_i of τ_i = m̂_i (J(ψ)ᵀ U)_i [kg, kg, kg m²]
  bool saturate = false;        // clamp |τ_i| ≤ tau_max
  Real tau_max = Real(0);       // [N, N, N m]
  bool rate_limit = false;      // clamp |τ_i,k − τ_i,k−1| ≤ tau_rate_max Ts
  Real tau_rate_max = Real(0);  // [N/s, N/s, N m/s]
};

template <typename Real>
struct AdrcParams {
  ChannelParams<Real> channel[kChannels];
  InputMapping mapping = InputMapping::kRotated;
  Real Ts = Real(0.01);  // controller period [s]
};

// Why a parameter set cannot run, as a static string naming the field and
// the rule (nullptr when it can). No allocation, no exception: firmware can
// call it.
template <typename Real>
const char* ValidateParams(const AdrcParams<Real>& p) {
  if (!(p.Ts > Real(0))) return "Ts: must be > 0";
  if (p.mapping != InputMapping::kRotated && p.mapping != InputMapping::kDiagonal)
    return "mapping: must be rotated or diagonal";
  for (int c = 0; c < kChannels; ++c) {
    const ChannelParams<Real>& ch = p.channel[c];
    const ObserverParams<Real>& o = ch.observer;
    if (o.n < 1 || o.n > kMaxStates) return "channel[].observer.n: must be in 1 … kMaxStates";
    if (o.form != ObserverForm::kCurrent && o.form != ObserverForm::kPredictive)
      return "channel[].observer.form: must be current or predictive";
    const int idx[4] = {o.output_index, o.p_index, o.v_index, o.f_index};
    for (int i : idx)
      if (i < 0 || i >= o.n) return "channel[].observer: a state index is outside 0 … n−1";
    for (int i = 0; i < kMaxStates; ++i) {
      const bool inside = i < o.n;
      if (!inside && (o.Bd[i] != Real(0) || o.L[i] != Real(0)))
        return "channel[].observer: Bd and L must be zero beyond n";
      for (int j = 0; j < kMaxStates; ++j)
        if ((!inside || j >= o.n) && o.Ad[i][j] != Real(0))
          return "channel[].observer.Ad: must be zero outside the top-left n × n block";
    }
    if (!(ch.b0 != Real(0))) return "channel[].b0: must be nonzero";
    if (!(ch.mass > Real(0))) return "channel[].mass: must be > 0";
    if (ch.saturate && !(ch.tau_max > Real(0))) return "channel[].tau_max: must be > 0";
    if (ch.rate_limit && !(ch.tau_rate_max > Real(0))) return "channel[].tau_rate_max: must be > 0";
  }
  return nullptr;
}

}  // namespace runtime
}  // namespace usvtune
