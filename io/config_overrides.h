// `--set path=value`: edits to the config document before it is validated,
// so that a key introduced by --set meets the same strict checks, with the
// same messages, as a key in the file.
//
//   path  : dotted keys; a numeric segment indexes an array
//           (`disturbance.0.amplitude`; `disturbance[0].amplitude` too).
//           Each segment is a non-empty key, optionally followed by
//           `[n]` indices; anything else (`a[0.b`, `a[0]]`, `a..b`,
//           `a[x]`) is an error naming the assignment.
//   value : parsed as JSON (`200`, `[5,5,5]`, `true`, `null`, `{"type":"bias"}`),
//           as strictly as a config file (duplicate keys and nesting
//           deeper than kMaxJsonDepth are errors); text that is not valid
//           JSON is taken as a string, so `controller.observer=GESO` needs
//           no quotes.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "io/json_path.h"

namespace usvtune {

struct ConfigOverride {
  std::string text;                                          // as given, for messages
  std::vector<std::variant<std::string, std::size_t>> path;  // keys and indices
  JsonPath target;  // the same path as the reader names it (`disturbance[0].amplitude`)
  nlohmann::json value;
};

// Throws ConfigError for a malformed assignment (no '=', empty path or
// segment).
ConfigOverride ParseOverride(std::string_view assignment);

// Sets the value, creating missing objects on the way. An index may be one
// past the end of an array, which appends. Throws ConfigError when the
// path runs through a value that is neither object nor array, or indexes
// past the end.
void ApplyOverride(const ConfigOverride& override, nlohmann::json* document);

void ApplyOverrides(std::span<const std::string> assignments, nlohmann::json* document);

}  // namespace usvtune
