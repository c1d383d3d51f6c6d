// equations.md §7: "At the same ω0, an N-variant's estimates carry less measurement
// noise than its plain variant's." The observer alone (core/estimation/eso.h) at
// ω0 = 10 rad/s, Ts = 0.01 s, fed y = p + N, N seeded Gaussian with
// σ = 0.01 m (usvtune::Rng), on a signal of the class both variants model.
//
// Each measured std is also checked against its prediction from the
// observer's own impulse response h (y → f̂): for white noise the steady
// std of f̂ − f is σ √(Σ h_k²). That ties the measurement to a number that is
// not random, so the asserted ratio is not a lucky draw.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/estimation/eso_design.h"
#include "core/model/random.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

using testing::ObserverTrace;
using testing::RunObserverChannel;

constexpr double kOmega0 = 10.0, kTs = 0.01, kSigma = 0.01;
constexpr double kSteady = 5.0;  // [s]: the transient is e^{−50}(50)⁵/5! ≈ 1e-14
constexpr double kT = 205.0;     // 20,000 steady samples

ObserverSpec Spec(ObserverKind kind) {
  ObserverSpec s;
  s.kind = kind;
  s.omegad = {1.0};
  return s;
}

// f = 2 + a sin(t + 0.4), U = 0, p(0) = v(0) = 0: a = 3 for the harmonic
// pair (both model it), a = 0 for the LESO pair (a sinusoid would leave
// LESO's deterministic periodic error, ≈ 0.3 a, which is not noise).
double TrueP(double t, double a) {
  return t * t + a * (std::sin(0.4) + t * std::cos(0.4) - std::sin(t + 0.4));
}
double TrueF(double t, double a) { return 2.0 + a * std::sin(t + 0.4); }

struct NoiseResult {
  double measured_std = 0;   // std of f̂ − f over the window
  double predicted_std = 0;  // σ √(Σ h²)
};

NoiseResult Measure(ObserverKind kind, double a, std::uint64_t seed) {
  const ObserverSpec spec = Spec(kind);
  const DiscreteEso<double> d =
      DesignDiscreteEso<double>(spec, kOmega0, kTs, ObserverForm::kCurrent);
  const int ip = PositionIndex(kind);
  const long K = std::lround(kT / kTs);
  Rng rng(seed);
  std::vector<double> y(K + 1), u(K + 1, 0.0);
  for (long k = 0; k <= K; ++k) y[k] = TrueP(k * kTs, a) + kSigma * rng.Normal();
  const ObserverTrace z = RunObserverChannel(d, ip, kTs, y, u);
  double sum = 0, sum2 = 0;
  long n = 0;
  for (long k = 0; k <= K; ++k) {
    if (k * kTs < kSteady) continue;
    const double e = z.f[k] - TrueF(k * kTs, a);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  NoiseResult r;
  const double mean = sum / n;
  r.measured_std = std::sqrt(sum2 / n - mean * mean);

  // Impulse response: y = δ at k = 1 (k = 0 is the reset), 10 s ≫ 1/ω0.
  const long Ki = std::lround(10.0 / kTs);
  std::vector<double> yi(Ki + 1, 0.0), ui(Ki + 1, 0.0);
  yi[1] = 1.0;
  const ObserverTrace h = RunObserverChannel(d, ip, kTs, yi, ui);
  double energy = 0;
  for (double hk : h.f) energy += hk * hk;
  r.predicted_std = kSigma * std::sqrt(energy);
  return r;
}

void ExpectLessNoise(ObserverKind plain, ObserverKind integral, double amp, double max_ratio) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const NoiseResult a = Measure(plain, amp, seed), b = Measure(integral, amp, seed);
    std::printf(
        "seed %llu: std(f̂ − f) %s %.4f (predicted %.4f), %s %.4f (predicted %.4f), "
        "ratio %.3f (predicted %.3f)\n",
        static_cast<unsigned long long>(seed), ObserverName(plain), a.measured_std, a.predicted_std,
        ObserverName(integral), b.measured_std, b.predicted_std, b.measured_std / a.measured_std,
        b.predicted_std / a.predicted_std);
    // Statistical agreement with the prediction: 20,000 samples correlated
    // over ≈ 1/(ω0 Ts) = 10 samples leave ≈ 2,000 independent ones, so the
    // sample std has a relative std of ≈ 1/√(2·2000) ≈ 1.6 %; 6 % is ≈ 4σ.
    EXPECT_NEAR(a.measured_std, a.predicted_std, 0.06 * a.predicted_std) << ObserverName(plain);
    EXPECT_NEAR(b.measured_std, b.predicted_std, 0.06 * b.predicted_std) << ObserverName(integral);
    EXPECT_LT(b.measured_std, max_ratio * a.measured_std)
        << ObserverName(integral) << " vs " << ObserverName(plain);
  }
}

TEST(EsoNoise, NhesoCarriesLessNoiseThanHeso) {
  // Measured ratio 0.469–0.477 over three seeds (predicted 0.475 from the
  // impulse responses: std 0.540 vs 1.137). A ratio of two sample stds has a
  // relative spread of ≈ 2.3 %, so 0.6 is > 10σ above the measurement, and
  // still claims a 40 % noise reduction.
  ExpectLessNoise(ObserverKind::kHeso, ObserverKind::kNheso, 3.0, 0.6);
}

TEST(EsoNoise, NlesoCarriesLessNoiseThanLeso) {
  // Measured 0.401–0.410 (predicted 0.408: std 0.0558 vs 0.1366); the same
  // 0.6 margin, > 15σ away.
  ExpectLessNoise(ObserverKind::kLeso, ObserverKind::kNleso, 0.0, 0.6);
}

}  // namespace
}  // namespace usvtune
