#include "core/estimation/eso_design.h"

#include <sstream>

namespace usvtune {

const char* ObserverName(ObserverKind k) {
  switch (k) {
    case ObserverKind::kLeso:
      return "LESO";
    case ObserverKind::kGeso:
      return "GESO";
    case ObserverKind::kHeso:
      return "HESO";
    case ObserverKind::kNleso:
      return "NLESO";
    case ObserverKind::kNgeso:
      return "NGESO";
    case ObserverKind::kNheso:
      return "NHESO";
  }
  return "?";
}

bool ObserverSpec::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (IsPolynomialVariant(kind) && geso_order < 1) {
    msg << "geso_order: " << geso_order << " must be >= 1";
  } else if (IsHarmonicVariant(kind) && omegad.empty()) {
    msg << "omegad: " << ObserverName(kind) << " needs at least one frequency";
  } else if (!(b0 > 0.0) || !std::isfinite(b0)) {
    msg << "b0: " << b0 << " must be > 0";
  } else if (StateCount(*this) > kMaxObserverStates) {
    msg << ObserverName(kind) << " with " << StateCount(*this) << " states exceeds the maximum of "
        << kMaxObserverStates;
  } else if (IsHarmonicVariant(kind)) {
    for (std::size_t i = 0; i < omegad.size() && msg.str().empty(); ++i) {
      if (!(omegad[i] > 0.0) || !std::isfinite(omegad[i]))
        msg << "omegad: " << omegad[i] << " must be > 0";
      // Two oscillators at one frequency are not observable from y.
      for (std::size_t j = 0; j < i && msg.str().empty(); ++j)
        if (omegad[i] == omegad[j]) msg << "omegad: frequency " << omegad[i] << " is listed twice";
    }
  }
  if (msg.str().empty()) return true;
  if (error) *error = msg.str();
  return false;
}

}  // namespace usvtune
