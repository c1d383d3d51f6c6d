#include "optimizers/identification/hull_identification.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/text/number_text.h"

namespace usvtune {
namespace {

constexpr int P = HullParams::kSize;

// Beyond this a sample count is no log's (2^62 samples), and the
// conversions below cannot overflow a size_t. Above 2^53 a double no longer
// holds every integer, so counts that large are approximate; no real log
// comes near them.
constexpr double kMaxCount = 4.611686018427388e18;

const char* StatusName(HullIdentificationSummary::Status s) {
  switch (s) {
    case HullIdentificationSummary::Status::kConverged:
      return "converged";
    case HullIdentificationSummary::Status::kNoConvergence:
      return "no convergence";
    case HullIdentificationSummary::Status::kFailure:
      return "failure";
  }
  return "?";
}

}  // namespace

std::size_t SegmentSteps(double segment_length_s, double Ts) {
  const double r = segment_length_s / Ts;
  if (!(r < kMaxCount)) return kUnreachableSamples;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(r)));
}

std::size_t EstimationEnd(std::size_t n, double holdout) {
  const auto end = static_cast<std::size_t>(std::floor((1.0 - holdout) * double(n - 1) + 1e-9));
  return holdout > 0 ? std::min(end, n - 2) : end;
}

bool HullIdentifierOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(segment_length_s > 0) || !std::isfinite(segment_length_s))
    return fail("segment_length_s: " + Num(segment_length_s) + " must be > 0");
  if (!(holdout_fraction >= 0 && holdout_fraction <= 0.9))
    return fail("holdout_fraction: " + Num(holdout_fraction) + " must be in [0, 0.9]");
  if (substeps < 1) return fail("substeps: " + std::to_string(substeps) + " must be >= 1");
  for (int i = 0; i < P; ++i) {
    // A mass must be > 0, a damping coefficient ≥ 0 (equations.md §13.3).
    const bool mass = i < 3;
    const auto admissible = [&](double v) { return std::isfinite(v) && (mass ? v > 0 : v >= 0); };
    const std::string name(HullParams::kNames[i]);
    const std::string need = mass ? " must be > 0" : " must be >= 0";
    for (const auto& [what, v] :
         {std::pair{"fixed.", &fixed[i]}, std::pair{"initial.", &initial[i]},
          std::pair{"lower.", &lower[i]}})
      if (*v && !admissible(**v)) return fail(what + name + ": " + Num(**v) + need);
    if (upper[i] && !(admissible(*upper[i]) && *upper[i] > 0))
      return fail("upper." + name + ": " + Num(*upper[i]) + " must be > 0 and finite");
    const double lo = lower[i].value_or(0.0);
    if (upper[i] && !(*upper[i] > lo))
      return fail("upper." + name + ": " + Num(*upper[i]) + " must be > lower." + name + " = " +
                  Num(lo));
    for (const auto& [what, v] :
         {std::pair{"fixed.", &fixed[i]}, std::pair{"initial.", &initial[i]}})
      if (*v && ((lower[i] && **v < *lower[i]) || (upper[i] && **v > *upper[i])))
        return fail(what + name + ": " + Num(**v) + " is outside [lower, upper] = [" +
                    Num(lower[i].value_or(lo)) + ", " +
                    (upper[i] ? Num(*upper[i]) : std::string("inf")) + "]");
  }
  for (int c = 0; c < kIdentChannels; ++c)
    if (noise_std[c] && !(*noise_std[c] > 0 && std::isfinite(*noise_std[c])))
      return fail("noise_std." + std::string(kIdentChannelNames[c]) + ": " + Num(*noise_std[c]) +
                  " must be > 0");
  if (!std::any_of(use.begin(), use.end(), [](bool b) { return b; }))
    return fail("use: no channel to fit");
  if (!(continuity_std_ratio > 0) || !std::isfinite(continuity_std_ratio))
    return fail("continuity_std_ratio: " + Num(continuity_std_ratio) + " must be > 0");
  if (!(loss_scale > 0) || !std::isfinite(loss_scale))
    return fail("loss_scale: " + Num(loss_scale) + " must be > 0");
  if (max_iterations < 1)
    return fail("max_iterations: " + std::to_string(max_iterations) + " must be >= 1");
  if (threads < 1) return fail("threads: " + std::to_string(threads) + " must be >= 1");
  for (const auto& [name, tol] : {std::pair{"function_tolerance", function_tolerance},
                                  std::pair{"parameter_tolerance", parameter_tolerance},
                                  std::pair{"gradient_tolerance", gradient_tolerance}})
    if (!(tol > 0) || !std::isfinite(tol))
      return fail(std::string(name) + ": " + Num(tol) + " must be > 0");
  if (smoothing.window_s && (!(*smoothing.window_s > 0) || !std::isfinite(*smoothing.window_s)))
    return fail("smoothing.window_s: " + Num(*smoothing.window_s) + " must be > 0");
  if (smoothing.order < 2)
    return fail("smoothing.order: " + std::to_string(smoothing.order) + " must be >= 2");
  if (!(warn_relative_std > 0) || !std::isfinite(warn_relative_std))
    return fail("warn_relative_std: " + Num(warn_relative_std) + " must be > 0");
  if (!input_gain.IsValid(error)) return false;
  // A gain that can scale every DOF at once leaves a common factor of the
  // gains and all nine coefficients free (equations.md §13.8): only a
  // coefficient held at a nonzero value removes it.
  if (input_gain.ScalesEveryInput() &&
      std::none_of(fixed.begin(), fixed.end(), [](const auto& v) { return v && *v != 0.0; }))
    return fail(
        "input_gain: the gains can scale every input together, so they and the nine "
        "coefficients are determined only up to a common factor; fix a coefficient at a nonzero "
        "value (e.g. fixed.m11 or fixed.m33)");
  if (!(warn_correlation > 0 && warn_correlation <= 1))
    return fail("warn_correlation: " + Num(warn_correlation) + " must be in (0, 1]");
  return true;
}

std::size_t HullIdentifierOptions::MinimumSamples(double Ts) const {
  const std::size_t steps = SegmentSteps(segment_length_s, Ts);
  if (steps == kUnreachableSamples) return kUnreachableSamples;
  // EstimationEnd(n) ≥ steps ⟺ (1 − h)(n − 1) + 1e-9 ≥ steps (and n − 2 ≥
  // steps with a hold-out); the floating-point candidate is then corrected
  // by the exact test, which is monotone in n.
  const double h = holdout_fraction;
  const double guess = std::ceil((double(steps) - 1e-9) / (1.0 - h)) + 1.0;
  if (!(guess < kMaxCount)) return kUnreachableSamples;
  std::size_t n =
      std::max<std::size_t>({static_cast<std::size_t>(guess), steps + (h > 0 ? 2 : 1), 3});
  while (n > 3 && EstimationEnd(n - 1, h) >= steps && (h == 0 || n - 1 >= steps + 2)) --n;
  while (EstimationEnd(n, h) < steps) ++n;
  return n;
}

std::string HullIdentificationSummary::BriefReport() const {
  return std::string(StatusName(status)) + ": " + std::to_string(iterations) + " iterations in " +
         std::to_string(fits) + (fits == 1 ? " fit, " : " fits, ") + Num(time_s) + " s, cost " +
         Num(initial_cost) + " -> " + Num(final_cost) + " (" + termination + ")";
}

}  // namespace usvtune
