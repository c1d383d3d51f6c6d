#include "core/scenario.h"

#include <cmath>
#include <sstream>

namespace usvtune {
namespace {

bool Fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}

template <typename T>
std::string Str(const T& v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

const char* kChannel[3] = {"x", "y", "n"};

}  // namespace

long SimOptions::steps() const { return std::lround(T / Ts); }

bool SimOptions::IsValid(std::string* error) const {
  if (!(Ts > 0.0) || !std::isfinite(Ts)) return Fail(error, "sim.Ts: " + Str(Ts) + " must be > 0");
  if (!(T > 0.0) || !std::isfinite(T)) return Fail(error, "sim.T: " + Str(T) + " must be > 0");
  const double k = T / Ts;
  if (std::abs(k - std::round(k)) > 1e-9 * k)
    return Fail(error, "sim.T: " + Str(T) + " must be a whole number of periods sim.Ts = " + Str(Ts));
  if (substeps < 1) return Fail(error, "sim.substeps: " + Str(substeps) + " must be >= 1");
  for (int i = 0; i < 3; ++i)
    if (!(error_bound[i] > 0.0))
      return Fail(error, "sim.error_bound[" + Str(i) + "]: " + Str(error_bound[i]) + " must be > 0");
  if (!(velocity_bound > 0.0))
    return Fail(error, "sim.velocity_bound: " + Str(velocity_bound) + " must be > 0");
  if (!initial_state.allFinite()) return Fail(error, "sim.initial_state: must be finite");
  return true;
}

ObserverSpec AdrcOptions::ChannelSpec(int channel) const {
  ObserverSpec s;
  s.kind = observer;
  s.geso_order = geso_order;
  s.omegad = omegad[channel];
  s.b0 = b0;
  return s;
}

bool AdrcOptions::IsValid(std::string* error) const {
  for (int i = 0; i < 3; ++i) {
    if (!(omega0[i] > 0.0) || !std::isfinite(omega0[i]))
      return Fail(error, std::string("controller.omega0 (") + kChannel[i] + "): " + Str(omega0[i]) + " must be > 0");
    if (!(omegac[i] > 0.0) || !std::isfinite(omegac[i]))
      return Fail(error, std::string("controller.omegac (") + kChannel[i] + "): " + Str(omegac[i]) + " must be > 0");
    std::string why;
    if (!ChannelSpec(i).IsValid(&why)) return Fail(error, "controller." + why);
  }
  if (IsHarmonicVariant(observer))
    for (int i = 1; i < 3; ++i)
      if (omegad[i].size() != omegad[0].size())
        return Fail(error, "controller.omegad: every channel needs the same number of frequencies");
  if (tau_max)
    for (int i = 0; i < 3; ++i)
      if (!((*tau_max)[i] > 0.0))
        return Fail(error, std::string("controller.tau_max (") + kChannel[i] + "): " + Str((*tau_max)[i]) + " must be > 0");
  return true;
}

bool Scenario::IsValid(std::string* error) const {
  for (int i = 0; i < HullParams::kSize; ++i) {
    if (!(nominal[i] > 0.0) || !std::isfinite(nominal[i]))
      return Fail(error, "vessel.params." + std::string(HullParams::kNames[i]) + ": " + Str(nominal[i]) + " must be > 0");
    if (!(plant[i] > 0.0) || !std::isfinite(plant[i]))
      return Fail(error, "vessel.plant_scale." + std::string(HullParams::kNames[i]) + ": plant value " + Str(plant[i]) + " must be > 0");
  }
  if (!sim.IsValid(error)) return false;
  if ((noise.std.array() < 0.0).any()) return Fail(error, "noise.std: must be >= 0");
  if (controller.type == ControllerOptions::Type::kAdrc) {
    if (!controller.adrc.IsValid(error)) return false;
  } else if (!controller.open_loop.schedule) {
    std::string why;
    if (!controller.open_loop.excitation.IsValid(&why))
      return Fail(error, "controller.excitation." + why);
  }
  return true;
}

}  // namespace usvtune
