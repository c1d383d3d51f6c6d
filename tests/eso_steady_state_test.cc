// The running observer alone (core/estimation/eso.h EsoBank, designed by
// core/estimation/eso_design.h) on one channel ÿ = f + b0 U with U held per sample,
// equations.md §7 "Expected behaviour":
//  - a plain variant's estimation error goes to zero on the class it models
//    (LESO: constant f; GESO m: degree ≤ m − 1; HESO: sinusoid at ωd plus a
//    bias), because A_d integrates the model exactly;
//  - an N-variant sees the trapezoid y_I, which is not ∫y: it converges
//    exactly to the trajectory the trapezoid implies (derived below), which
//    is unbiased and within (ωTs)²/12 of the truth;
//  - LESO leaves a periodic error on a sinusoid, of the size its error
//    transfer function predicts.
// The plant is integrated in closed form (no integrator error): f is known
// analytically and the held U adds an exact piecewise quadratic.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "core/estimation/eso.h"
#include "core/estimation/eso_design.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::Integrator;
using testing::ObserverTrace;
using testing::RunObserverChannel;

// f(t) = c0 + c1 t + c2 t² + Σ a_i sin(ω_i t + φ_i), with closed-form
// antiderivatives F1 (∫f) and F2 (∫∫f).
struct Disturbance {
  double c0 = 0, c1 = 0, c2 = 0;
  struct Sine {
    double a, w, phi;
  };
  std::vector<Sine> sines;

  double F(double t) const {
    double s = c0 + t * (c1 + t * c2);
    for (const Sine& q : sines) s += q.a * std::sin(q.w * t + q.phi);
    return s;
  }
  double dF(double t) const {  // ḟ
    double s = c1 + 2 * c2 * t;
    for (const Sine& q : sines) s += q.a * q.w * std::cos(q.w * t + q.phi);
    return s;
  }
  double F1(double t) const {
    double s = t * (c0 + t * (c1 / 2 + t * c2 / 3));
    for (const Sine& q : sines) s -= q.a / q.w * std::cos(q.w * t + q.phi);
    return s;
  }
  double F2(double t) const {
    double s = t * t * (c0 / 2 + t * (c1 / 6 + t * c2 / 12));
    for (const Sine& q : sines) s -= q.a / (q.w * q.w) * std::sin(q.w * t + q.phi);
    return s;
  }
};

// Exact samples of p, v, f for p(0) = p0, v(0) = v0 and U held.
struct Channel {
  std::vector<double> t, p, v, f, u;
};

Channel Simulate(const Disturbance& d, double p0, double v0, double b0, double Ts, long K,
                 double u_amp, double u_omega) {
  Channel c;
  double pu = 0, vu = 0;  // the part driven by U: exact per held step
  for (long k = 0; k <= K; ++k) {
    const double t = k * Ts;
    const double u = u_amp * std::sin(u_omega * t);
    c.t.push_back(t);
    c.p.push_back(p0 + v0 * t + d.F2(t) - d.F2(0) - d.F1(0) * t + pu);
    c.v.push_back(v0 + d.F1(t) - d.F1(0) + vu);
    c.f.push_back(d.F(t));
    c.u.push_back(u);
    pu += vu * Ts + 0.5 * b0 * u * Ts * Ts;
    vu += b0 * u * Ts;
  }
  return c;
}

ObserverSpec Spec(ObserverKind kind, int m, std::vector<double> wd = {1.0}) {
  ObserverSpec s;
  s.kind = kind;
  s.geso_order = m;
  s.omegad = std::move(wd);
  return s;
}

struct Case {
  std::string name;
  ObserverSpec spec;
  Disturbance dist;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// Each plain variant with a disturbance of its class.
std::vector<Case> ClassCases(bool integral) {
  auto k = [&](ObserverKind plain, ObserverKind n) { return integral ? n : plain; };
  const std::string pre = integral ? "N" : "";
  Disturbance constant{1.5, 0, 0, {}};
  Disturbance ramp{1.0, -0.3, 0, {}};
  Disturbance quadratic{1.0, -0.5, 0.1, {}};
  Disturbance sine_bias{2.0, 0, 0, {{3.0, 1.0, 0.4}}};
  Disturbance two_sines{-1.0, 0, 0, {{3.0, 1.0, 0.4}, {1.5, 2.0, -1.0}}};
  return {
      {pre + "LESO_constant", Spec(k(ObserverKind::kLeso, ObserverKind::kNleso), 3), constant},
      {pre + "GESO_m1_constant", Spec(k(ObserverKind::kGeso, ObserverKind::kNgeso), 1), constant},
      {pre + "GESO_m2_ramp", Spec(k(ObserverKind::kGeso, ObserverKind::kNgeso), 2), ramp},
      {pre + "GESO_m3_quadratic", Spec(k(ObserverKind::kGeso, ObserverKind::kNgeso), 3), quadratic},
      {pre + "GESO_m3_constant", Spec(k(ObserverKind::kGeso, ObserverKind::kNgeso), 3), constant},
      {pre + "HESO_sine_bias", Spec(k(ObserverKind::kHeso, ObserverKind::kNheso), 3, {1.0}),
       sine_bias},
      {pre + "HESO_constant", Spec(k(ObserverKind::kHeso, ObserverKind::kNheso), 3, {1.0}),
       constant},
      {pre + "HESO_two_sines", Spec(k(ObserverKind::kHeso, ObserverKind::kNheso), 3, {1.0, 2.0}),
       two_sines},
  };
}

constexpr double kOmega0 = 10.0;  // [rad/s]
constexpr double kTs = 0.01;      // [s]
constexpr double kT = 20.0;       // horizon [s]
constexpr double kSteady = 6.0;  // window start [s]: e^{−ω0 t}(ω0 t)^{n−1}/(n−1)! ≤ 1e-17
constexpr double kP0 = 0.3, kV0 = -0.2;
// "Zero error": 1e-6 of each signal's amplitude over the window. With the
// plant in closed form the residual is rounding (measured ≤ 1e-10 relative);
// the LESO periodic error this must exclude is ≈ 0.3 of the amplitude.
constexpr double kZeroTol = 1e-6;

struct WindowError {
  double p = 0, v = 0, f = 0;              // max |estimate − expected|
  double p_amp = 0, v_amp = 0, f_amp = 0;  // max |expected| over the window
};

// Compares the trace with expected (p, v, f) over t ≥ kSteady.
WindowError Compare(const Channel& c, const ObserverTrace& z, const std::vector<double>& p,
                    const std::vector<double>& v, const std::vector<double>& f) {
  WindowError w;
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    if (c.t[k] < kSteady) continue;
    w.p = std::max(w.p, std::abs(z.p[k] - p[k]));
    w.v = std::max(w.v, std::abs(z.v[k] - v[k]));
    w.f = std::max(w.f, std::abs(z.f[k] - f[k]));
    w.p_amp = std::max(w.p_amp, std::abs(p[k]));
    w.v_amp = std::max(w.v_amp, std::abs(v[k]));
    w.f_amp = std::max(w.f_amp, std::abs(f[k]));
  }
  return w;
}

// The amplitude scale of the errors: the estimates are driven by f, whose
// effect on p and v is f/ω0² and f/ω0; p and v themselves can be large
// (quadratic f makes p ∝ t⁴) without making the task harder.
void ExpectZero(const WindowError& w, double tol, const std::string& what) {
  const double fs = std::max(w.f_amp, 1.0);
  EXPECT_LE(w.f, tol * fs) << what << ": f error " << w.f << ", amplitude " << w.f_amp;
  EXPECT_LE(w.v, tol * std::max(w.v_amp, fs / kOmega0)) << what << ": v error " << w.v;
  EXPECT_LE(w.p, tol * std::max(w.p_amp, fs / (kOmega0 * kOmega0))) << what << ": p error " << w.p;
  std::printf("%-28s errors p %.2e  v %.2e  f %.2e  (f amplitude %.2f)\n", what.c_str(), w.p, w.v,
              w.f, w.f_amp);
}

class PlainVariantOnItsClass : public ::testing::TestWithParam<std::tuple<Case, ObserverForm>> {};

TEST_P(PlainVariantOnItsClass, EstimationErrorVanishes) {
  const auto& [c, form] = GetParam();
  const DiscreteEso<double> d = DesignDiscreteEso<double>(c.spec, kOmega0, kTs, form);
  const long K = std::lround(kT / kTs);
  // U: a sampled-and-held sinusoid, so that B_d and the timing of U_k matter.
  const Channel ch = Simulate(c.dist, kP0, kV0, c.spec.b0, kTs, K, 0.5, 0.7);
  const ObserverTrace z = RunObserverChannel(d, PositionIndex(c.spec.kind), kTs, ch.p, ch.u);
  ExpectZero(Compare(ch, z, ch.p, ch.v, ch.f), kZeroTol, c.name);
}

std::string CaseName(const ::testing::TestParamInfo<std::tuple<Case, ObserverForm>>& info) {
  return std::get<0>(info.param).name +
         (std::get<1>(info.param) == ObserverForm::kCurrent ? "_current" : "_predictive");
}

INSTANTIATE_TEST_SUITE_P(Classes, PlainVariantOnItsClass,
                         ::testing::Combine(::testing::ValuesIn(ClassCases(false)),
                                            ::testing::Values(ObserverForm::kCurrent,
                                                              ObserverForm::kPredictive)),
                         CaseName);

// ---------------------------------------------------------------------------
// N-variants. The trapezoid sum of samples of y obeys Euler–Maclaurin:
//   y_I,k = ∫₀^{t_k} y dt + Σ_j B_2j Ts^{2j}/(2j)! [y^{(2j−1)}(t_k) − y^{(2j−1)}(0)]
// (B2 = 1/6, B4 = −1/30). The constants at 0 shift p_I only, a free state.
// The rest makes y_I the exact p_I of a model trajectory with
//   p* = (1 + Ts²/12 D² − Ts⁴/720 D⁴ + …) p,
// which for e^{st} is the factor (sTs/2) coth(sTs/2): on a sinusoid at ω
// the factor g = (θ/2) cot(θ/2), θ = ωTs (≈ 1 − θ²/12); on a polynomial p a
// finite sum. p* stays in the class, so with U = 0 the observer converges to
// (p*, ṗ*, p̈*) exactly, and the truth is missed by (g − 1) on the
// oscillating part and Ts²/12 p̈ on the polynomial part: O(Ts²), unbiased.

double TrapezoidGain(double omega, double Ts) {
  const double h = 0.5 * omega * Ts;
  return h / std::tan(h);
}

class IntegralVariantOnItsClass : public ::testing::TestWithParam<std::tuple<Case, ObserverForm>> {
};

TEST_P(IntegralVariantOnItsClass, ConvergesToTrapezoidTrajectory) {
  const auto& [c, form] = GetParam();
  const DiscreteEso<double> d = DesignDiscreteEso<double>(c.spec, kOmega0, kTs, form);
  const long K = std::lround(kT / kTs);
  const Channel ch = Simulate(c.dist, kP0, kV0, c.spec.b0, kTs, K, 0.0, 0.0);  // U = 0
  const ObserverTrace z = RunObserverChannel(d, PositionIndex(c.spec.kind), kTs, ch.p, ch.u);
  // p* = p + Ts²/12 (p̈_poly) − Ts⁴/720 p''''_poly + Σ (g_i − 1) S_i, with
  // p̈_poly = c0 + c1 t + c2 t² and S_i = −a_i/ω_i² sin(ω_i t + φ_i).
  const Disturbance& q = c.dist;
  const double h2 = kTs * kTs / 12.0, h4 = std::pow(kTs, 4) / 720.0;
  std::vector<double> ps(ch.t.size()), vs(ch.t.size()), fs(ch.t.size());
  double bound_f = h2 * 2 * std::abs(q.c2);  // |f* − f| bound, for the report
  for (const auto& s : q.sines) bound_f += std::abs(TrapezoidGain(s.w, kTs) - 1.0) * s.a;
  for (std::size_t k = 0; k < ch.t.size(); ++k) {
    const double t = ch.t[k];
    ps[k] = ch.p[k] + h2 * (q.c0 + t * (q.c1 + t * q.c2)) - h4 * 2 * q.c2;
    vs[k] = ch.v[k] + h2 * (q.c1 + 2 * q.c2 * t);
    fs[k] = ch.f[k] + h2 * 2 * q.c2;
    for (const auto& s : q.sines) {
      const double g1 = TrapezoidGain(s.w, kTs) - 1.0, ph = s.w * t + s.phi;
      ps[k] += g1 * (-s.a / (s.w * s.w) * std::sin(ph));
      vs[k] += g1 * (-s.a / s.w * std::cos(ph));
      fs[k] += g1 * (s.a * std::sin(ph));
    }
  }
  ExpectZero(Compare(ch, z, ps, vs, fs), kZeroTol, c.name + " vs p*");
  // And against the truth: within the derived O(Ts²) offset (+ the zero tol).
  const WindowError truth = Compare(ch, z, ch.p, ch.v, ch.f);
  EXPECT_LE(truth.f, bound_f + kZeroTol * std::max(truth.f_amp, 1.0)) << c.name;
  std::printf("%-28s |f̂ − f| %.2e ≤ derived %.2e\n", c.name.c_str(), truth.f, bound_f);
}

TEST_P(IntegralVariantOnItsClass, HeldInputStaysWithinTrapezoidBound) {
  // With a held U the U-driven part of y is piecewise quadratic with
  // ÿ = b0 U_j on step j, so the trapezoid overestimates each step by exactly
  // Ts³/12 b0 U_j: y_I carries the extra d_k = Ts²/12 · Ts b0 Σ_{j<k} U_j =
  // Ts²/12 v_U(t_k). That is not in the class. For U ≪ ω0 the observer maps
  // a slow perturbation of p_I to ḋ, d̈, d⃛ on p, v, f, so the extra errors are
  // Ts²/12 b0 (|U|, |U̇|, |Ü|) ≤ Ts²/12 b0 A (1, ω_U, ω_U²), on top of the
  // class offset of the previous test. Bound: twice their sum (the O(ω_U/ω0)
  // deviation of the observer from a pure differentiator, and the staircase
  // of U, are well inside a factor 2).
  const auto& [c, form] = GetParam();
  const DiscreteEso<double> d = DesignDiscreteEso<double>(c.spec, kOmega0, kTs, form);
  const long K = std::lround(kT / kTs);
  const double A = 0.5, wu = 0.7;
  const Channel ch = Simulate(c.dist, kP0, kV0, c.spec.b0, kTs, K, A, wu);
  const ObserverTrace z = RunObserverChannel(d, PositionIndex(c.spec.kind), kTs, ch.p, ch.u);
  const WindowError w = Compare(ch, z, ch.p, ch.v, ch.f);
  const Disturbance& q = c.dist;
  const double h2 = kTs * kTs / 12.0;
  // Class offsets (previous test) for p, v, f: Ts²/12 (max|p̈|, max|p⃛|, max|p''''|)
  // over the window, from f, plus the U terms.
  double fmax = 0, dfmax = 0;
  for (std::size_t k = 0; k < ch.t.size(); ++k)
    if (ch.t[k] >= kSteady) {
      fmax = std::max(fmax, std::abs(q.F(ch.t[k])));
      dfmax = std::max(dfmax, std::abs(q.dF(ch.t[k])));
    }
  double ddf = 2 * std::abs(q.c2);
  for (const auto& s : q.sines) ddf += s.a * s.w * s.w;
  const double b0 = c.spec.b0;
  const double bound_p = 2 * h2 * (fmax + b0 * A);
  const double bound_v = 2 * h2 * (dfmax + b0 * A * wu);
  const double bound_f = 2 * h2 * (ddf + b0 * A * wu * wu);
  EXPECT_LE(w.p, bound_p) << c.name;
  EXPECT_LE(w.v, bound_v) << c.name;
  EXPECT_LE(w.f, bound_f) << c.name;
  std::printf("%-28s held U: p %.2e ≤ %.2e, v %.2e ≤ %.2e, f %.2e ≤ %.2e\n", c.name.c_str(), w.p,
              bound_p, w.v, bound_v, w.f, bound_f);
}

INSTANTIATE_TEST_SUITE_P(Classes, IntegralVariantOnItsClass,
                         ::testing::Combine(::testing::ValuesIn(ClassCases(true)),
                                            ::testing::Values(ObserverForm::kCurrent,
                                                              ObserverForm::kPredictive)),
                         CaseName);

// ---------------------------------------------------------------------------
// LESO on a sinusoid: a periodic error of the predicted size.

TEST(LesoOnSinusoid, LeavesThePredictedPeriodicError) {
  // Continuous LESO error dynamics (e = y − ẑ): ė1 = e2 − l1 e1,
  // ė2 = e3 − l2 e1, ė3 = ḟ − l3 e1 give
  //   E3(s)/F(s) = s (s² + l1 s + l2) / (s + ω0)³,  l1 = 3ω0, l2 = 3ω0²,
  // so at ω ≪ ω0, |E3| ≈ 3ω/ω0 |F| — 30 % at ω = 1, ω0 = 10 (not (ω/ω0)³:
  // the error is first order in ω). The discrete observer approaches this
  // as Ts → 0, with O(ω0 Ts) deviations: at ω0 Ts = 0.01, ±3 % is three
  // times that (measured −0.2 % current, +0.2 % predictive).
  const double a = 3.0, w = 1.0;
  const std::complex<double> s(0.0, w);
  const double l1 = 3 * kOmega0, l2 = 3 * kOmega0 * kOmega0;
  const double predicted = a * std::abs(s * (s * s + l1 * s + l2) / std::pow(s + kOmega0, 3.0));
  const double Ts = 0.001;
  const long K = std::lround(30.0 / Ts);
  Disturbance dist{0, 0, 0, {{a, w, 0.0}}};
  for (ObserverForm form : {ObserverForm::kCurrent, ObserverForm::kPredictive}) {
    const DiscreteEso<double> d =
        DesignDiscreteEso<double>(Spec(ObserverKind::kLeso, 3), kOmega0, Ts, form);
    const Channel ch = Simulate(dist, kP0, kV0, 1.0, Ts, K, 0.5, 0.7);
    const ObserverTrace z = RunObserverChannel(d, 0, Ts, ch.p, ch.u);
    double amp = 0;
    for (std::size_t k = 0; k < ch.t.size(); ++k)
      if (ch.t[k] >= 10.0) amp = std::max(amp, std::abs(z.f[k] - ch.f[k]));
    std::printf("LESO periodic |f̂ − f| = %.4f, continuous prediction %.4f (ratio %.4f)\n", amp,
                predicted, amp / predicted);
    EXPECT_GT(amp, 0.97 * predicted);
    EXPECT_LT(amp, 1.03 * predicted);
  }
}

// ---------------------------------------------------------------------------
// Far from the origin: y = 1000 + 0.5 t + 3 sin t (so f = −3 sin t, U = 0).

struct FarFit {
  double bias = 0;      // constant term of the fit of p̂ − p on [1, sin t, cos t]
  double residual = 0;  // max |p̂ − p − fit|: what the fit does not explain
};

// Least squares over the window [10, 60] s; p̂ − p is periodic at ω = 1 in
// steady state, so the constant term is its bias.
FarFit FitBias(const std::vector<double>& t, const std::vector<double>& e) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 10.0) continue;
    const Eigen::Vector3d r(1.0, std::sin(t[k]), std::cos(t[k]));
    ata += r * r.transpose();
    atb += r * e[k];
  }
  const Eigen::Vector3d x = ata.ldlt().solve(atb);
  FarFit fit;
  fit.bias = x[0];
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= 10.0)
      fit.residual =
          std::max(fit.residual,
                   std::abs(e[k] - x.dot(Eigen::Vector3d(1.0, std::sin(t[k]), std::cos(t[k])))));
  return fit;
}

struct FarSignal {
  std::vector<double> t, y, u;
};

FarSignal Far(double Ts) {
  FarSignal s;
  for (long k = 0; k <= std::lround(60.0 / Ts); ++k) {
    const double t = k * Ts;
    s.t.push_back(t);
    s.y.push_back(1000.0 + 0.5 * t + 3.0 * std::sin(t));
    s.u.push_back(0.0);
  }
  return s;
}

std::vector<double> Error(const std::vector<double>& est, const FarSignal& s) {
  std::vector<double> e(est.size());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = est[k] - s.y[k];
  return e;
}

TEST(IntegralVariantsFarFromOrigin, PositionEstimatesAreUnbiased) {
  const FarSignal s = Far(kTs);
  for (const ObserverSpec& spec : {Spec(ObserverKind::kNleso, 3), Spec(ObserverKind::kNgeso, 3),
                                   Spec(ObserverKind::kNheso, 3, {1.0})}) {
    for (ObserverForm form : {ObserverForm::kCurrent, ObserverForm::kPredictive}) {
      const DiscreteEso<double> d = DesignDiscreteEso<double>(spec, kOmega0, kTs, form);
      const ObserverTrace z = RunObserverChannel(d, 1, kTs, s.y, s.u);
      const FarFit fit = FitBias(s.t, Error(z.p, s));
      // The ramp and the constant are in every class (constant f = 0 part),
      // and the trapezoid only rescales the sinusoid: the steady error is a
      // pure sinusoid at ω = 1 with zero mean. What is left is the rounding
      // of y_I ≈ 1000 t ≤ 6e4 (ε·6e4 ≈ 1e-11 per sample, amplified by the
      // observer's p gain ≈ 4 ω0): 1e-6 m is far above it and far below the
      // 2.5 mm of a staircase y_I (next test).
      EXPECT_LT(std::abs(fit.bias), 1e-6) << ObserverName(spec.kind);
      std::printf("%-6s %-10s bias %.2e m, unexplained %.2e m\n", ObserverName(spec.kind),
                  form == ObserverForm::kCurrent ? "current" : "predictive", fit.bias,
                  fit.residual);
      if (spec.kind == ObserverKind::kNheso) {
        // NHESO with ωd = 1 models the signal exactly: p̂ = p*, i.e.
        // p̂ − p = (g − 1) · 3 sin t, g = (Ts/2) cot(Ts/2) (≈ −2.5e-5 m).
        const double g1 = TrapezoidGain(1.0, kTs) - 1.0;
        double worst = 0;
        for (std::size_t k = 0; k < s.t.size(); ++k)
          if (s.t[k] >= 10.0)
            worst = std::max(worst, std::abs(z.p[k] - s.y[k] - g1 * 3.0 * std::sin(s.t[k])));
        EXPECT_LT(worst, 1e-7) << "NHESO p̂ − p* (|g − 1| · 3 = " << std::abs(g1) * 3 << ")";
      }
    }
  }
}

TEST(IntegralVariantsFarFromOrigin, StaircaseIntegralIsBiased) {
  // A left-Riemann y_I,k = y_I,k−1 + Ts y_k−1 equals the trapezoid minus
  // Ts/2 (y_k − y_0): the observer sees p_I shifted by −Ts/2 y, so p̂ shifts
  // by −Ts/2 ẏ = −Ts/2 (0.5 + 3 cos t), whose mean is −Ts/2 · 0.5 = −2.5 mm. The
  // same metric as above must see it (to 1 %: the O(Ts²) terms are 1e-5 of it).
  const FarSignal s = Far(kTs);
  for (const ObserverSpec& spec : {Spec(ObserverKind::kNleso, 3), Spec(ObserverKind::kNgeso, 3),
                                   Spec(ObserverKind::kNheso, 3, {1.0})}) {
    const DiscreteEso<double> d =
        DesignDiscreteEso<double>(spec, kOmega0, kTs, ObserverForm::kCurrent);
    const ObserverTrace z = RunObserverChannel(d, 1, kTs, s.y, s.u, Integrator::kLeftRiemann);
    const FarFit fit = FitBias(s.t, Error(z.p, s));
    const double expected = -kTs / 2 * 0.5;
    EXPECT_NEAR(fit.bias, expected, 0.01 * std::abs(expected)) << ObserverName(spec.kind);
    std::printf("%-6s left-Riemann y_I: bias %.4e m (derived %.4e)\n", ObserverName(spec.kind),
                fit.bias, expected);
  }
}

TEST(IntegralVariantsFarFromOrigin, DiscretizedContinuousObserverIsBiasedByMetres) {
  // equations.md §19 (fix): the continuous N-observer ż = (A − LC) z + B U + L y_I,
  // discretized with y_I held over each period, is biased in proportion to
  // the slope of y_I, which is y itself ≈ 1000 m here. The designed discrete
  // observer above is unbiased to 1e-6 m; this one must be off by > 0.1 m
  // (docs/equations.md §19 C8 quotes tens of metres).
  const FarSignal s = Far(kTs);
  for (const ObserverSpec& spec :
       {Spec(ObserverKind::kNleso, 3), Spec(ObserverKind::kNheso, 3, {1.0})}) {
    const EsoModel<double> m = ContinuousEsoModel<double>(spec);
    const VecX<double> L = ContinuousEsoGain<double>(spec, kOmega0);
    const int n = static_cast<int>(m.A.rows());
    MatX<double> aug = MatX<double>::Zero(n + 2, n + 2);
    aug.topLeftCorner(n, n) = m.A;
    aug.topLeftCorner(n, n).col(0) -= L;
    aug.block(0, n, n, 1) = m.B;
    aug.block(0, n + 1, n, 1) = L;
    const MatX<double> e = (aug * kTs).exp();
    const MatX<double> Phi = e.topLeftCorner(n, n);
    const VecX<double> Gu = e.block(0, n, n, 1), Gy = e.block(0, n + 1, n, 1);
    VecX<double> z = VecX<double>::Zero(n);
    z[1] = s.y[0];
    double y_int = 0;
    std::vector<double> p(s.t.size());
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      if (k > 0) y_int += 0.5 * kTs * (s.y[k] + s.y[k - 1]);
      p[k] = z[1];
      z = Phi * z + Gu * s.u[k] + Gy * y_int;
    }
    const FarFit fit = FitBias(s.t, Error(p, s));
    EXPECT_GT(std::abs(fit.bias), 0.1) << ObserverName(spec.kind);
    std::printf("%-6s continuous observer, y_I held: bias %.3f m\n", ObserverName(spec.kind),
                fit.bias);
  }
}

}  // namespace
}  // namespace usvtune
