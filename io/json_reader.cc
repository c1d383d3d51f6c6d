#include "io/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <vector>

#include "io/closest_match.h"

namespace usvtune {
namespace {

using nlohmann::json;

// 1-based line and column of the character at 0-based offset `pos`.
std::pair<int, int> LineColumn(std::string_view text, std::size_t pos) {
  pos = std::min(pos, text.size());
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < pos; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return {line, static_cast<int>(pos - line_start) + 1};
}

// nlohmann's message without its "[json.exception…] parse error at line
// L, column C: " prefix, whose position we compute ourselves.
std::string ParseErrorDetail(const std::string& what) {
  const std::size_t at = what.find("parse error");
  if (at == std::string::npos) return what;
  const std::size_t colon = what.find(": ", at);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

// Where the first array or object deeper than `limit` levels opens: a
// scan that skips strings, run only to place the error of a document the
// parser found too deep (so the brackets before it are well formed).
std::size_t OffsetTooDeep(std::string_view text, int limit) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return text.size();
}

struct TooDeep {};

// Rejects duplicate keys and nesting deeper than kMaxJsonDepth while
// nlohmann parses. Each open container keeps only its own keys and the
// member or element being parsed, and the path of a duplicate is built
// from those when it is reported: O(1) work per event, so the check is
// linear in the document (a path copied into every frame made it
// quadratic in the depth).
class StrictCheck {
 public:
  StrictCheck(std::string_view source, const JsonPath& at) : source_(source), at_(at) {}

  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        // `depth` counts the containers around this one.
        if (depth >= kMaxJsonDepth) throw TooDeep{};
        frames_.push_back({event == json::parse_event_t::array_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw ConfigError::At(source_, Path(), "duplicate key " + JsonReader::Quote(f.key));
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        Advance();
        break;
      case json::parse_event_t::value:
        Advance();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array;
    std::unordered_set<std::string> keys;
    std::string key;    // the member being parsed (objects)
    std::size_t index;  // the element being parsed (arrays)
  };
  // The path of the member or element being parsed.
  JsonPath Path() const {
    JsonPath p = at_;
    for (const Frame& f : frames_) p = f.is_array ? p.Index(f.index) : p.Key(f.key);
    return p;
  }
  void Advance() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  }

  std::string_view source_;
  JsonPath at_;
  std::vector<Frame> frames_;
};

std::string Position(std::string_view text, std::string_view source, std::size_t offset) {
  const auto [line, column] = LineColumn(text, offset);
  return std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace

json ParseJsonStrict(std::string_view text, std::string_view source, const JsonPath& at) {
  try {
    StrictCheck check(source, at);
    return json::parse(text.begin(), text.end(), std::ref(check));
  } catch (const TooDeep&) {
    throw ConfigError(Position(text, source, OffsetTooDeep(text, kMaxJsonDepth)) +
                      ": invalid JSON: arrays and objects nested deeper than " +
                      std::to_string(kMaxJsonDepth) + " levels");
  } catch (const json::parse_error& e) {
    // `byte` counts the characters read, the offending one included.
    throw ConfigError(Position(text, source, e.byte == 0 ? 0 : e.byte - 1) +
                      ": invalid JSON: " + ParseErrorDetail(e.what()));
  } catch (const json::exception& e) {
    // e.g. a number too large for a double.
    throw ConfigError(std::string(source) + ": invalid JSON: " + e.what());
  }
}

void JsonReader::Fail(const JsonPath& path, std::string_view what) const {
  throw ConfigError::At(source_, path, what);
}

std::string JsonReader::Show(const json& value) {
  // A --set value that is not JSON is kept as a string of whatever bytes
  // were given; replacing invalid UTF-8 keeps dump() from throwing.
  std::string s = value.dump(-1, ' ', false, json::error_handler_t::replace);
  constexpr std::size_t kMax = 60;
  if (s.size() > kMax) s = s.substr(0, kMax - 3) + "...";
  return s;
}

std::string JsonReader::Quote(std::string_view s) {
  return json(std::string(s)).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string JsonReader::ShowNumber(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, res.ptr);
}

bool JsonReader::Given(const JsonNode& node) const {
  if (node.value == nullptr) return false;
  if (!node.value->is_null()) return true;
  if (node.path.element())
    Fail(node.path,
         "null is not allowed as an array element (null means \"not given\" only for an object "
         "member)");
  return false;
}

JsonNode JsonReader::Root(const json& document) const {
  JsonNode root{&document, {}};
  if (!document.is_object())
    Fail({}, "the configuration must be a JSON object, not " + Show(document));
  return root;
}

JsonNode JsonReader::Child(const JsonNode& object, std::string_view key) const {
  JsonNode out{nullptr, object.path.Key(key)};
  if (Given(object) && object.value->is_object()) {
    const auto it = object.value->find(key);
    if (it != object.value->end()) out.value = &*it;
  }
  return out;
}

void JsonReader::ExpectObject(const JsonNode& node, std::string_view what) const {
  if (Given(node) && !node.value->is_object())
    Fail(node.path, Show(*node.value) + " must be " + std::string(what));
}

void JsonReader::ExpectArray(const JsonNode& node, std::string_view what) const {
  if (Given(node) && !node.value->is_array())
    Fail(node.path, Show(*node.value) + " must be " + std::string(what));
}

void JsonReader::CheckKeys(
    const JsonNode& object, std::span<const std::string_view> allowed,
    const std::function<std::optional<std::string>(std::string_view)>& misplaced) const {
  if (!Given(object)) return;
  for (const auto& [key, value] : object.value->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    if (misplaced)
      if (std::optional<std::string> why = misplaced(key)) Fail(object.path.Key(key), *why);
    std::string msg = "unknown key \"" + key + "\" " +
                      (object.path.root() ? "at top level" : "in " + object.path.str());
    if (const std::optional<std::string> best = ClosestMatch(key, allowed))
      msg += "; did you mean \"" + *best + "\"?";
    else
      msg += " (valid keys: " + JoinNames(allowed) + ")";
    // Named by file only: the path is in the sentence already.
    throw ConfigError(source_ + ": " + msg);
  }
}

void JsonReader::Require(const JsonNode& object, std::string_view key) const {
  if (!Child(object, key).present())
    Fail(object.path, "missing required key \"" + std::string(key) + "\"");
}

std::string JsonReader::Describe(Bound bound) {
  switch (bound) {
    case Bound::kAny:
      return "a number";
    case Bound::kPositive:
      return "a number > 0";
    case Bound::kNonNegative:
      return "a number >= 0";
  }
  return "a number";
}

std::string JsonReader::Violation(double x, Bound bound) {
  if (!std::isfinite(x)) return "must be finite";
  if (bound == Bound::kPositive && !(x > 0.0)) return "must be > 0";
  if (bound == Bound::kNonNegative && !(x >= 0.0)) return "must be >= 0";
  return {};
}

double JsonReader::CheckedNumber(const JsonNode& node, Bound bound,
                                 std::string_view expected) const {
  if (!node.value->is_number())
    Fail(node.path, Show(*node.value) + " must be " + std::string(expected));
  const double x = node.value->get<double>();
  if (const std::string why = Violation(x, bound); !why.empty())
    Fail(node.path, Show(*node.value) + " " + why);
  return x;
}

double JsonReader::Number(const JsonNode& node, double fallback, Bound bound) const {
  if (!Given(node)) return fallback;
  return CheckedNumber(node, bound, Describe(bound));
}

Eigen::VectorXd JsonReader::Numbers(const JsonNode& node, const Eigen::VectorXd& fallback, int n,
                                    Bound bound, bool scalar_ok) const {
  if (!Given(node)) return fallback;
  const std::string array = "an array of " + std::to_string(n) + " numbers";
  const std::string expected = scalar_ok ? Describe(bound) + " or " + array : array;
  const json& v = *node.value;
  if (scalar_ok && v.is_number())
    return Eigen::VectorXd::Constant(n, CheckedNumber(node, bound, expected));
  if (!v.is_array()) Fail(node.path, Show(v) + " must be " + expected);
  if (static_cast<int>(v.size()) != n)
    Fail(node.path, "has " + std::to_string(v.size()) + " element" + (v.size() == 1 ? "" : "s") +
                        "; expected " + std::to_string(n));
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i)
    out[i] = CheckedNumber({&v[i], node.path.Index(i)}, bound, Describe(bound));
  return out;
}

Eigen::Vector3d JsonReader::Vector3(const JsonNode& node, const Eigen::Vector3d& fallback,
                                    Bound bound, bool scalar_ok) const {
  return Numbers(node, fallback, 3, bound, scalar_ok);
}

long long JsonReader::Integer(const JsonNode& node, long long fallback, long long minimum,
                              long long maximum) const {
  if (!Given(node)) return fallback;
  const json& v = *node.value;
  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) about
  // "[" + std::to_string(…).
  std::string range = "[";
  range.append(std::to_string(minimum)).append(", ").append(std::to_string(maximum)).append("]");
  const bool open_ended = maximum == std::numeric_limits<int>::max();
  if (!v.is_number_integer())
    Fail(node.path, Show(v) + " must be an integer " +
                        (open_ended ? ">= " + std::to_string(minimum) : "in " + range));
  // Compared as written (nlohmann keeps a JSON integer in 64 bits, signed
  // or unsigned), before any narrowing: 4294967297 must not become 1.
  const bool too_large =
      v.is_number_unsigned() &&
      v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long long>::max());
  const long long x = too_large ? 0 : v.get<long long>();
  if (!too_large && x < minimum)
    Fail(node.path, Show(v) + (open_ended ? " must be >= " + std::to_string(minimum)
                                          : " must be an integer in " + range));
  if (too_large || x > maximum)
    Fail(node.path, Show(v) + (open_ended ? " is too large: must be an integer in " + range
                                          : " must be an integer in " + range));
  return x;
}

std::uint64_t JsonReader::Seed(const JsonNode& node, std::uint64_t fallback) const {
  if (!Given(node)) return fallback;
  const json& v = *node.value;
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) Fail(node.path, Show(v) + " must be >= 0");
  Fail(node.path, Show(v) + " must be a non-negative integer");
}

bool JsonReader::Bool(const JsonNode& node, bool fallback) const {
  if (!Given(node)) return fallback;
  if (!node.value->is_boolean()) Fail(node.path, Show(*node.value) + " must be true or false");
  return node.value->get<bool>();
}

std::string JsonReader::String(const JsonNode& node, std::string fallback) const {
  if (!Given(node)) return fallback;
  if (!node.value->is_string()) Fail(node.path, Show(*node.value) + " must be a string");
  return node.value->get<std::string>();
}

int JsonReader::Choice(const JsonNode& node, std::span<const std::string_view> values,
                       int fallback) const {
  if (!Given(node)) return fallback;
  const std::string list = JoinNames(values);
  if (!node.value->is_string()) Fail(node.path, Show(*node.value) + " must be one of " + list);
  const std::string s = node.value->get<std::string>();
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] == s) return static_cast<int>(i);
  std::string msg = Show(*node.value) + " is not one of " + list;
  if (const std::optional<std::string> best = ClosestMatch(s, values))
    msg += "; did you mean \"" + *best + "\"?";
  Fail(node.path, msg);
}

}  // namespace usvtune
