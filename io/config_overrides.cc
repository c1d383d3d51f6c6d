#include "io/config_overrides.h"

#include <charconv>

#include "io/json_path.h"
#include "io/json_reader.h"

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

  // segment := key ('[' digits ']')*, segments joined by '.'. `a[0].b` is
  // accepted as a spelling of `a.0.b`, so a path copied from an error
  // message works.
  const std::string quoted = JsonReader::Quote(path);
  const auto bad_at = [&](std::size_t i, const std::string& why) {
    Bad(assignment, why + " at character " + std::to_string(i + 1) + " of the path " + quoted);
  };
  std::size_t i = 0;
  while (true) {
    const std::size_t start = i;
    while (i < path.size() && path[i] != '.' && path[i] != '[' && path[i] != ']') ++i;
    if (i == start) {
      if (i < path.size() && path[i] == ']') bad_at(i, "']' without '['");
      Bad(assignment, "empty segment in path " + quoted);
    }
    const std::string key(path.substr(start, i - start));
    std::size_t index = 0;
    if (IsIndex(key, &index)) {
      out.path.emplace_back(index);
      out.target = out.target.Index(index);
    } else {
      out.path.emplace_back(key);
      out.target = out.target.Key(key);
    }
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i + 1);
      const std::size_t stop = path.find_first_of(".[", i + 1);
      if (close == std::string_view::npos || (stop != std::string_view::npos && stop < close))
        bad_at(i, "'[' without ']'");
      if (!IsIndex(path.substr(i + 1, close - i - 1), &index))
        bad_at(i + 1, JsonReader::Quote(path.substr(i + 1, close - i - 1)) +
                          " is not an array index (expected [0], [1], …)");
      out.path.emplace_back(index);
      out.target = out.target.Index(index);
      i = close + 1;
    }
    if (i == path.size()) break;
    if (path[i] == ']') bad_at(i, "']' without '['");
    if (path[i] != '.') bad_at(i, "expected '.' or '['");
    ++i;  // past the '.'
    if (i == path.size()) Bad(assignment, "empty segment in path " + quoted);
  }

  // Not valid JSON: the text itself, as a string. Valid JSON is read as
  // strictly as a config, its errors named by the assignment.
  if (!json::accept(value.begin(), value.end())) {
    out.value = std::string(value);
    return out;
  }
  out.value = ParseJsonStrict(value, "--set " + std::string(assignment), out.target);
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
