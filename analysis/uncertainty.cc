#include "analysis/uncertainty.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "core/model/random.h"
#include "core/text/number_text.h"

namespace usvtune {
namespace {

// Sub-streams of a draw: quantity q of draw i reads the stream seeded by
// StreamSeed(StreamSeed(seed, q), i). Fixed numbers, so that adding a
// quantity never moves the others.
enum Stream : std::uint64_t {
  kHullStream = 0,
  kPlantScaleStream,
  kAmplitudeStream,
  kFrequencyStream,
  kDirectionStream,
  kWaveHeightStream,
  kNoiseLevelStream,
  kB0Stream,
  kNoiseSeedStream,
  kWaveSeedStream,
};

// Redraws of one scale factor before its distribution is taken to have
// (almost) no mass above 0, as for the hull (HullSampler).
constexpr long kMaxRejections = HullSampler::kMaxRejectionsPerDraw;

std::uint64_t SubSeed(std::uint64_t seed, Stream q, std::uint64_t index) {
  return StreamSeed(StreamSeed(seed, q), index);
}

double DrawOnce(const Distribution& d, Rng& rng) {
  return d.kind == Distribution::Kind::kUniform ? rng.Uniform(d.a, d.b) : d.a + d.b * rng.Normal();
}

// The draw of `d` from its own stream; 1 (or 0 for an offset) when absent.
double Draw(const std::optional<Distribution>& d, double absent, bool positive, std::uint64_t seed,
            Stream q, std::uint64_t index, long* rejected) {
  if (!d) return absent;
  Rng rng(SubSeed(seed, q, index));
  for (long r = 0; r <= kMaxRejections; ++r) {
    const double x = DrawOnce(*d, rng);
    if (!positive || x > 0) {
      *rejected += r;
      return x;
    }
  }
  throw std::invalid_argument("uncertainty: draw " + std::to_string(index) + ": " +
                              std::to_string(kMaxRejections) +
                              " draws in a row of a scale factor were <= 0");
}

struct DisturbanceFactors {
  double amplitude = 1.0, frequency = 1.0, direction = 0.0, wave_height = 1.0;
  std::uint64_t wave_seed = 0;
};

// Force magnitudes scale by `amplitude` (wind through its speed, since the
// force goes as V²); only wind and waves have an earth-frame direction.
void Perturb(const DisturbanceFactors& f, DisturbanceTerm* term) {
  std::visit(
      [&](auto& t) {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, BiasDisturbance>) {
          t.value *= f.amplitude;
        } else if constexpr (std::is_same_v<T, SinusoidDisturbance>) {
          t.amplitude *= f.amplitude;
          t.omega *= f.frequency;
        } else if constexpr (std::is_same_v<T, PolynomialDisturbance>) {
          t.d0 *= f.amplitude;
          t.d1 *= f.amplitude;
          t.d2 *= f.amplitude;
        } else if constexpr (std::is_same_v<T, WindOptions>) {
          t.speed_m_s *= std::sqrt(f.amplitude);
          t.direction_rad += f.direction;
        } else {
          t.gain *= f.amplitude;
          t.hs_m *= f.wave_height;
          t.tp_s /= f.frequency;
          t.direction_rad += f.direction;
          t.seed = f.wave_seed;
        }
      },
      *term);
}

Scenario Build(const Scenario& base, const UncertaintySpec& spec, const HullSampler* sampler,
               std::uint64_t i, long* rejected, long* hull_rejected) {
  const std::uint64_t seed = spec.seed;
  Scenario s = base;
  HullParams theta = base.plant;
  if (sampler) {
    // The config's own plant/model ratio (vessel.plant_scale) stays on top
    // of the drawn hull.
    // The config's own plant/model ratio (vessel.plant_scale) stays on top
    // of the drawn hull.
    const HullDraw d = sampler->Draw(StreamSeed(seed, kHullStream), i);
    for (int j = 0; j < HullParams::kSize; ++j)
      theta[j] = d.theta[j] * (base.plant[j] / base.nominal[j]);
    *rejected += d.rejected;
    *hull_rejected += d.rejected;
  }
  const double scale = Draw(spec.plant_scale, 1.0, true, seed, kPlantScaleStream, i, rejected);
  for (int j = 0; j < HullParams::kSize; ++j) theta[j] *= scale;
  s.plant = theta;
  if (spec.controller_model == UncertaintySpec::ControllerModel::kDrawn)
    s.nominal = theta;
  else if (spec.hull)
    s.nominal = spec.hull->mean;

  DisturbanceFactors f;
  f.amplitude = Draw(spec.disturbance_amplitude, 1.0, true, seed, kAmplitudeStream, i, rejected);
  f.frequency = Draw(spec.disturbance_frequency, 1.0, true, seed, kFrequencyStream, i, rejected);
  f.direction = Draw(spec.disturbance_direction, 0.0, false, seed, kDirectionStream, i, rejected);
  f.wave_height = Draw(spec.wave_height, 1.0, true, seed, kWaveHeightStream, i, rejected);
  f.wave_seed = SubSeed(seed, kWaveSeedStream, i);
  for (DisturbanceTerm& t : s.disturbances) Perturb(f, &t);

  s.noise.std *= Draw(spec.noise_level, 1.0, true, seed, kNoiseLevelStream, i, rejected);
  s.noise.seed = SubSeed(seed, kNoiseSeedStream, i);
  s.controller.adrc.b0 *= Draw(spec.b0, 1.0, true, seed, kB0Stream, i, rejected);

  std::string error;
  if (!s.IsValid(&error))
    throw std::invalid_argument("uncertainty: draw " + std::to_string(i) + ": " + error);
  return s;
}

void CheckSpec(const UncertaintySpec& spec) {
  std::string error;
  if (!spec.IsValid(&error)) throw std::invalid_argument("uncertainty: " + error);
}

}  // namespace

double Distribution::Mean() const { return kind == Kind::kUniform ? 0.5 * (a + b) : a; }

double Distribution::Variance() const {
  return kind == Kind::kUniform ? (b - a) * (b - a) / 12.0 : b * b;
}

bool Distribution::IsValid(const std::string& name, bool positive, std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = name + ": " + m;
    return false;
  };
  if (!std::isfinite(a) || !std::isfinite(b)) return fail("the parameters must be finite");
  if (kind == Kind::kUniform) {
    if (a > b) return fail("range [" + Num(a) + ", " + Num(b) + "]: lo must be <= hi");
    if (positive && !(a > 0))
      return fail("range [" + Num(a) + ", " + Num(b) + "]: lo must be > 0 (a scale factor)");
  } else {
    if (!(b >= 0)) return fail("std " + Num(b) + " must be >= 0");
    if (positive && !(a > 0)) return fail("mean " + Num(a) + " must be > 0 (a scale factor)");
  }
  return true;
}

bool UncertaintySpec::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (samples < 1) return fail("samples: " + std::to_string(samples) + " must be >= 1");
  if (hull && !hull->IsValid(error)) {
    if (error) *error = "hull." + *error;
    return false;
  }
  const std::pair<const char*, const std::optional<Distribution>*> scales[] = {
      {"plant_scale", &plant_scale},
      {"disturbance_amplitude", &disturbance_amplitude},
      {"disturbance_frequency", &disturbance_frequency},
      {"wave_height", &wave_height},
      {"noise_level", &noise_level},
      {"b0", &b0}};
  for (const auto& [name, d] : scales)
    if (*d && !(*d)->IsValid(name, true, error)) return false;
  if (disturbance_direction &&
      !disturbance_direction->IsValid("disturbance_direction", false, error))
    return false;
  return true;
}

Scenario DrawScenario(const Scenario& base, const UncertaintySpec& spec, std::uint64_t index,
                      long* rejected) {
  CheckSpec(spec);
  long r = 0, hull_r = 0;
  std::optional<HullSampler> sampler;
  if (spec.hull) sampler.emplace(*spec.hull);
  Scenario s = Build(base, spec, sampler ? &*sampler : nullptr, index, &r, &hull_r);
  if (rejected) *rejected = r;
  return s;
}

std::vector<Scenario> DrawScenarios(const Scenario& base, const UncertaintySpec& spec,
                                    long* rejected) {
  CheckSpec(spec);
  std::optional<HullSampler> sampler;
  if (spec.hull) sampler.emplace(*spec.hull);
  std::vector<Scenario> out;
  out.reserve(static_cast<std::size_t>(spec.samples));
  long r = 0, hull_rejected = 0;
  for (long i = 0; i < spec.samples; ++i)
    out.push_back(Build(base, spec, sampler ? &*sampler : nullptr, static_cast<std::uint64_t>(i),
                        &r, &hull_rejected));
  if (hull_rejected > spec.samples)  // more than half of the draws made (equations.md §17)
    throw std::invalid_argument("uncertainty: hull: " + std::to_string(hull_rejected) + " of " +
                                std::to_string(hull_rejected + spec.samples) +
                                " draws had a parameter <= 0 (more than half): the covariance is "
                                "too wide for this model");
  if (rejected) *rejected = r;
  return out;
}

}  // namespace usvtune
