#include "io/config_overrides.h"

#include <charconv>

#include "io/json_path.h"

namespace usvtune {
namespace {

using nlohmann::json;

[[noreturn]] void Bad(std::string_view assignment, std::string_view why) {
  throw ConfigError("--set " + std::string(assignment) + ": " + std::string(why));
}

bool IsIndex(std::string_view s, std::size_t* index) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *index);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

ConfigOverride ParseOverride(std::string_view assignment) {
  ConfigOverride out;
  out.text = std::string(assignment);
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) Bad(assignment, "expected path=value (no '=')");
  const std::string_view path = assignment.substr(0, eq);
  const std::string_view value = assignment.substr(eq + 1);
  if (path.empty()) Bad(assignment, "empty path before '='");

  // `a[0].b` is accepted as a spelling of `a.0.b`, so a path copied from
  // an error message works.
  std::string dotted;
  for (char c : path) {
    if (c == '[') {
      dotted += '.';
    } else if (c != ']') {
      dotted += c;
    }
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string seg = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (seg.empty()) Bad(assignment, "empty segment in path \"" + std::string(path) + "\"");
    std::size_t index = 0;
    if (IsIndex(seg, &index)) {
      out.path.emplace_back(index);
    } else {
      out.path.emplace_back(seg);
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  // Not valid JSON: the text itself, as a string.
  out.value = json::parse(value.begin(), value.end(), nullptr, /*allow_exceptions=*/false);
  if (out.value.is_discarded()) out.value = std::string(value);
  return out;
}

void ApplyOverride(const ConfigOverride& override, json* document) {
  json* node = document;
  std::string where;  // the path so far, for messages
  for (const auto& segment : override.path) {
    if (const std::string* key = std::get_if<std::string>(&segment)) {
      if (node->is_null()) *node = json::object();
      if (!node->is_object())
        Bad(override.text, (where.empty() ? "the document" : where) + " is " +
                               std::string(node->type_name()) + ", not an object");
      node = &(*node)[*key];
      where += where.empty() ? *key : "." + *key;
    } else {
      const std::size_t index = std::get<std::size_t>(segment);
      if (node->is_null()) *node = json::array();
      if (node->is_object()) {
        // A numeric key of an object is just a key.
        node = &(*node)[std::to_string(index)];
      } else if (node->is_array()) {
        if (index > node->size())
          Bad(override.text, "index " + std::to_string(index) + " is out of range: " + where +
                                 " has " + std::to_string(node->size()) + " elements");
        if (index == node->size()) node->push_back(nullptr);
        node = &(*node)[index];
      } else {
        Bad(override.text,
            where + " is " + std::string(node->type_name()) + ", not an array or object");
      }
      where.append("[").append(std::to_string(index)).append("]");
    }
  }
  *node = override.value;
}

void ApplyOverrides(std::span<const std::string> assignments, json* document) {
  for (const std::string& a : assignments) ApplyOverride(ParseOverride(a), document);
}

}  // namespace usvtune
