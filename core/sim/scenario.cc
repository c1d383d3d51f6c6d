#include "core/sim/scenario.h"

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

namespace usvtune {
namespace {

bool Fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}

// Shortest form that reads back as the same double (up to 17 digits).
template <typename T>
std::string Str(const T& v) {
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    if constexpr (std::is_floating_point_v<T>) {
      if (std::stod(s.str()) == v || digits == 17) return s.str();
    } else {
      return s.str();
    }
  }
  return {};
}

const char* kChannel[3] = {"x", "y", "psi"};

}  // namespace

std::optional<std::size_t> FirstNonIncreasing(std::span<const double> t) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) return i;
  return std::nullopt;
}

long SimOptions::steps() const { return std::lround(T / Ts); }

bool SimOptions::IsValid(std::string* error) const {
  if (!(Ts > 0.0) || !std::isfinite(Ts)) return Fail(error, "sim.Ts: " + Str(Ts) + " must be > 0");
  if (!(T > 0.0) || !std::isfinite(T)) return Fail(error, "sim.T: " + Str(T) + " must be > 0");
  const double k = T / Ts;
  if (!(k <= kMaxSteps))
    return Fail(error, "sim.Ts: T / Ts = " + Str(T) + " s / " + Str(Ts) + " s = " + Str(k) +
                           " steps; at most " + Str(kMaxSteps) +
                           " are supported (raise sim.Ts or lower sim.T)");
  if (std::abs(k - std::round(k)) > 1e-9 * k)
    return Fail(error,
                "sim.T: " + Str(T) + " must be a whole number of periods sim.Ts = " + Str(Ts));
  if (substeps < 1) return Fail(error, "sim.substeps: " + Str(substeps) + " must be >= 1");
  for (int i = 0; i < 3; ++i)
    if (!(error_bound[i] > 0.0))
      return Fail(error,
                  "sim.error_bound[" + Str(i) + "]: " + Str(error_bound[i]) + " must be > 0");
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
      return Fail(error, std::string("controller.omega0 (") + kChannel[i] + "): " + Str(omega0[i]) +
                             " must be > 0");
    if (!(omegac[i] > 0.0) || !std::isfinite(omegac[i]))
      return Fail(error, std::string("controller.omegac (") + kChannel[i] + "): " + Str(omegac[i]) +
                             " must be > 0");
    std::string why;
    if (!ChannelSpec(i).IsValid(&why))
      return Fail(error, std::string("controller (") + kChannel[i] + "): " + why);
  }
  if (IsHarmonicVariant(observer))
    for (int i = 1; i < 3; ++i)
      if (omegad[i].size() != omegad[0].size())
        return Fail(error, "controller.omegad: every channel needs the same number of frequencies");
  return true;
}

PidGains PidOptions::ChannelGains(int channel) const {
  PidGains g = PidGains::FromBandwidth(omegac[channel], omegaf[channel]);
  if (gains) {
    g.kp = gains->kp[channel];
    g.ki = gains->ki[channel];
    g.kd = gains->kd[channel];
    g.tt = PidGains::DefaultTrackingTime(g.kd, g.ki);
  }
  if (tt) g.tt = (*tt)[channel];
  return g;
}

bool PidOptions::IsValid(std::string* error) const {
  const auto check = [&](const char* key, int i, double v, bool zero_ok) {
    if ((zero_ok ? v >= 0.0 : v > 0.0) && std::isfinite(v)) return true;
    return Fail(error, std::string("controller.") + key + " (" + kChannel[i] + "): " + Str(v) +
                           (zero_ok ? " must be >= 0" : " must be > 0"));
  };
  for (int i = 0; i < 3; ++i) {
    if (!check("omegaf", i, omegaf[i], false)) return false;
    if (!gains && !check("omegac", i, omegac[i], false)) return false;
    if (gains && !(check("kp", i, gains->kp[i], false) && check("ki", i, gains->ki[i], true) &&
                   check("kd", i, gains->kd[i], true)))
      return false;
    // Tt = +inf (no back-calculation) is allowed in code; a config cannot
    // write it.
    if (tt && !((*tt)[i] > 0.0))
      return Fail(error, std::string("controller.tt (") + kChannel[i] + "): " + Str((*tt)[i]) +
                             " must be > 0");
    if (!tt && !(ChannelGains(i).tt > 0.0))
      return Fail(error, std::string("controller.tt (") + kChannel[i] +
                             "): the default sqrt(kd / ki) is 0 with kd = 0; give tt");
  }
  return true;
}

bool ControllerOptions::IsValid(std::string* error) const {
  const auto positive = [&](const std::optional<Eigen::Vector3d>& limit, const char* key) {
    if (limit)
      for (int i = 0; i < 3; ++i)
        if (!((*limit)[i] > 0.0))
          return Fail(error, std::string("controller.") + key + " (" + kChannel[i] +
                                 "): " + Str((*limit)[i]) + " must be > 0");
    return true;
  };
  if (!positive(tau_max, "tau_max") || !positive(tau_rate_max, "tau_rate_max")) return false;
  if (type == Type::kPid) return pid.IsValid(error);
  return type != Type::kAdrc || adrc.IsValid(error);
}

bool Scenario::IsValid(std::string* error) const {
  for (int i = 0; i < HullParams::kSize; ++i) {
    if (!(nominal[i] > 0.0) || !std::isfinite(nominal[i]))
      return Fail(error, "vessel.params." + std::string(HullParams::kNames[i]) + ": " +
                             Str(nominal[i]) + " must be > 0");
    if (!(plant[i] > 0.0) || !std::isfinite(plant[i]))
      return Fail(error, "vessel.plant_scale." + std::string(HullParams::kNames[i]) +
                             ": plant value " + Str(plant[i]) + " must be > 0");
  }
  if (!sim.IsValid(error)) return false;
  if ((noise.std.array() < 0.0).any()) return Fail(error, "noise.std: must be >= 0");
  if (reference.type == ReferenceOptions::Type::kTable) {
    if (!reference.table) return Fail(error, "reference.file: no table loaded");
    // Extrapolating a spline past its data is a guess, not a reference.
    if (reference.table->t_front() > 0.0 || reference.table->t_back() < sim.T)
      return Fail(error, "reference.file: the table covers t in [" +
                             Str(reference.table->t_front()) + ", " +
                             Str(reference.table->t_back()) + "] s; the run needs [0, " +
                             Str(sim.T) + "] (sim.T)");
  }
  for (std::size_t i = 0; i < disturbances.size(); ++i) {
    // Named only on failure: IsValid runs for every simulator a tune or
    // a bench builds, and the stream behind Str was 2.3 % of a batch run.
    const auto at = [i] { return "disturbance[" + Str(i) + "]"; };
    if (const auto* w = std::get_if<WaveOptions>(&disturbances[i])) {
      if (!(w->tp_s > 0.0)) return Fail(error, at() + ".tp: " + Str(w->tp_s) + " must be > 0");
      if (!(w->hs_m >= 0.0)) return Fail(error, at() + ".hs: " + Str(w->hs_m) + " must be >= 0");
      if (!(w->gamma >= 1.0))
        return Fail(error, at() + ".gamma: " + Str(w->gamma) + " must be >= 1");
      if (w->components < 1)
        return Fail(error, at() + ".components: " + Str(w->components) + " must be >= 1");
    } else if (const auto* d = std::get_if<WindOptions>(&disturbances[i])) {
      if (!(d->speed_m_s >= 0.0))
        return Fail(error, at() + ".speed: " + Str(d->speed_m_s) + " must be >= 0");
      if (!(d->rho_air > 0.0 && d->length_m > 0.0 && d->frontal_area_m2 > 0.0 &&
            d->lateral_area_m2 > 0.0))
        return Fail(error, at() + ": rho, length and the areas must be > 0");
    }
  }
  if (!controller.IsValid(error)) return false;
  if (controller.type != ControllerOptions::Type::kOpenLoop) return true;
  if (const auto& sch = controller.open_loop.schedule) {
    if (sch->t.size() != sch->tau_b.size() || sch->t.empty())
      return Fail(error, "controller.input_csv: needs as many forces as times, and at least one");
    if (const std::optional<std::size_t> i = FirstNonIncreasing(sch->t))
      return Fail(error,
                  "controller.input_csv: t must increase strictly (row " + Str(*i + 1) + ")");
  } else {
    std::string why;
    if (!controller.open_loop.excitation.IsValid(&why))
      return Fail(error, "controller.excitation." + why);
  }
  return true;
}

}  // namespace usvtune
