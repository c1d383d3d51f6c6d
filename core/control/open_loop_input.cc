#include "core/control/open_loop_input.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/model/random.h"

namespace usvtune {

bool ExcitationOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(omega_min > 0.0))
    msg << "omega_min: " << omega_min << " must be > 0";
  else if (!(omega_max > omega_min))
    msg << "omega_max: " << omega_max << " must be > omega_min (" << omega_min << ")";
  else if (components < 1)
    msg << "components: " << components << " must be >= 1";
  else if ((amplitude.array() < 0.0).any())
    msg << "amplitude: must be >= 0";
  if (msg.str().empty()) return true;
  if (error) *error = msg.str();
  return false;
}

OpenLoopInput::OpenLoopInput(const ExcitationOptions& excitation, double duration_s)
    : ex_(excitation), duration_(duration_s) {
  Rng rng(ex_.seed);
  if (ex_.type == ExcitationOptions::Type::kMultisine) {
    // Log-spaced grid of 3K frequencies over [omega_min, omega_max].
    const int count = 3 * ex_.components;
    omega_.resize(count);
    phase_.resize(count);
    const double ratio = std::log(ex_.omega_max / ex_.omega_min);
    for (int j = 0; j < count; ++j) {
      const double frac = count == 1 ? 0.0 : static_cast<double>(j) / (count - 1);
      omega_[j] = ex_.omega_min * std::exp(ratio * frac);
      phase_[j] = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    }
  } else {
    for (int i = 0; i < 3; ++i) chirp_phase_[i] = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  }
}

OpenLoopInput::OpenLoopInput(const InputSchedule& schedule) : replay_(true), schedule_(schedule) {}

Eigen::Vector3d OpenLoopInput::Evaluate(double t) {
  if (replay_) {
    const auto& ts = schedule_.t;
    if (ts.empty() || t < ts.front()) return Eigen::Vector3d::Zero();
    while (cursor_ + 1 < ts.size() && ts[cursor_ + 1] <= t) ++cursor_;
    return schedule_.tau_b[cursor_];
  }
  Eigen::Vector3d tau = ex_.offset;
  if (ex_.type == ExcitationOptions::Type::kMultisine) {
    // Each of K components has amplitude A √(2/K): the sum has RMS A.
    const double scale = std::sqrt(2.0 / ex_.components);
    for (int j = 0; j < ex_.components; ++j)
      for (int i = 0; i < 3; ++i) {
        const int k = 3 * j + i;
        tau[i] += ex_.amplitude[i] * scale * std::sin(omega_[k] * t + phase_[k]);
      }
  } else {
    // Linear chirp from omega_min at t = 0 to omega_max at t = duration.
    const double rate = (ex_.omega_max - ex_.omega_min) / duration_;
    const double arg = ex_.omega_min * t + 0.5 * rate * t * t;
    for (int i = 0; i < 3; ++i) tau[i] += ex_.amplitude[i] * std::sin(arg + chirp_phase_[i]);
  }
  return tau;
}

}  // namespace usvtune
