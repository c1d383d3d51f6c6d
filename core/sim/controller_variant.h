// What a tune searches, a bench column runs and a gains file holds: one of
// the six ADRC observer variants or the PID baseline (equations.md §15).
// One value type, so that the tuning, the results and the readers carry
// "which controller" without a PID special case beside every ObserverKind.
#pragma once

#include <compare>
#include <optional>
#include <string_view>

#include "core/estimation/eso_design.h"

namespace usvtune {

class ControllerVariant {
 public:
  // LESO by default, like AdrcOptions' first entry.
  constexpr ControllerVariant() = default;
  // Implicit: every observer names its ADRC variant, so a list of
  // observers is a list of variants.
  constexpr ControllerVariant(ObserverKind observer)  // NOLINT(google-explicit-constructor)
      : observer_(observer) {}
  static constexpr ControllerVariant Adrc(ObserverKind observer) {
    return ControllerVariant(observer);
  }
  static constexpr ControllerVariant Pid() { return ControllerVariant(true, ObserverKind::kLeso); }

  constexpr bool is_pid() const { return pid_; }
  // The observer of an ADRC variant (meaningless for the PID).
  constexpr ObserverKind observer() const { return observer_; }
  // ωd is a gain of HESO and NHESO only.
  bool has_omegad() const { return !pid_ && IsHarmonicVariant(observer_); }
  // "LESO" … "NHESO", or "PID".
  const char* name() const { return pid_ ? kPidName : ObserverName(observer_); }

  // The six observers first (in ObserverKind order), then the PID.
  friend constexpr auto operator<=>(const ControllerVariant&, const ControllerVariant&) = default;

  static constexpr const char* kPidName = "PID";

 private:
  constexpr ControllerVariant(bool pid, ObserverKind observer) : pid_(pid), observer_(observer) {}
  bool pid_ = false;
  ObserverKind observer_ = ObserverKind::kLeso;
};

// "LESO" … "NHESO" or "PID" (exact case), else nullopt.
inline std::optional<ControllerVariant> ParseControllerVariant(std::string_view name) {
  if (name == ControllerVariant::kPidName) return ControllerVariant::Pid();
  for (int k = 0; k < 6; ++k) {
    const auto kind = static_cast<ObserverKind>(k);
    if (name == ObserverName(kind)) return ControllerVariant::Adrc(kind);
  }
  return std::nullopt;
}

}  // namespace usvtune
