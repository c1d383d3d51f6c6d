// How the export writers print numbers (docs/runtime.md, "Export files"):
// JSON, YAML and MATLAB take the shortest text that reads back to the same
// double (std::to_chars), the C header 17 significant digits (%.17g, which
// round-trips too and is what C compilers' own docs recommend for doubles).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "runtime/adrc_params.h"

namespace usvtune {

// Shortest round-trip text of a finite double ("0.1", "4", "1e-07").
inline std::string ShortestText(double x) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// As ShortestText, but always with a '.' or an exponent, so that a typed
// reader (YAML for ROS 2 parameters) sees a double and not an integer.
inline std::string FloatText(double x) {
  std::string s = ShortestText(x);
  if (std::isfinite(x) && s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// %.17g: 17 significant digits.
inline std::string Digits17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

inline constexpr std::string_view kExportChannelNames[runtime::kChannels] = {"x", "y", "psi"};

inline std::string_view FormName(runtime::ObserverForm f) {
  return f == runtime::ObserverForm::kPredictive ? "predictive" : "current";
}
inline std::string_view MappingName(runtime::InputMapping m) {
  return m == runtime::InputMapping::kDiagonal ? "diagonal" : "rotated";
}

}  // namespace usvtune
