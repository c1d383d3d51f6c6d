// Strict, path-aware reading of a JSON document (the config schema of
// docs/config_reference.md is written with these): every value is checked
// for type and range, every object for unknown keys, and each failure
// throws a ConfigError that names the file, the path, the value and the
// rule, e.g.
//
//   paper.json: controller.omega0: "ten" must be a number > 0 or an array of 3 numbers
//   paper.json: unknown key "controler" at top level; did you mean "controller"?
//
// JSON null as an object member means "not given": the default applies.
// That lets `--set key=null` undo a key without editing the file. An array
// element has no default, so null there is an error naming the element.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "io/json_path.h"

namespace usvtune {

// The deepest nesting of arrays and objects a document may have. Configs
// need a handful of levels; the limit keeps a hostile `[[[[…` from costing
// memory and time in proportion to its depth.
inline constexpr int kMaxJsonDepth = 64;

// Parses `text`, rejecting duplicate keys (the JSON standard leaves them
// undefined and nlohmann would keep the last one silently) and nesting
// deeper than kMaxJsonDepth. Syntax errors become "<source>:<line>:<column>:
// invalid JSON: …"; a duplicate key is named by its path, prefixed by
// `at` (where the text sits in a larger document, for a --set value).
// Time and memory are linear in the size of the text.
nlohmann::json ParseJsonStrict(std::string_view text, std::string_view source,
                               const JsonPath& at = {});

// A value and where it is; `value` is nullptr when the key is absent.
struct JsonNode {
  const nlohmann::json* value = nullptr;
  JsonPath path;
  // Given and not null.
  bool present() const { return value != nullptr && !value->is_null(); }
};

// What range a number must lie in.
enum class Bound { kAny, kPositive, kNonNegative };

class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  [[noreturn]] void Fail(const JsonPath& path, std::string_view what) const;

  // The value shown in messages: its JSON text, shortened when long
  // (control characters escaped, invalid UTF-8 replaced).
  static std::string Show(const nlohmann::json& value);
  // `s` in double quotes, escaped as Show escapes a string.
  static std::string Quote(std::string_view s);
  // The shortest text that reads back as x ("10", not JSON's "10.0").
  static std::string ShowNumber(double x);

  JsonNode Root(const nlohmann::json& document) const;
  // The member `key` of an object node (absent when the object is).
  JsonNode Child(const JsonNode& object, std::string_view key) const;

  // Present nodes must be objects / arrays; absent ones pass.
  void ExpectObject(const JsonNode& node, std::string_view what = "an object") const;
  void ExpectArray(const JsonNode& node, std::string_view what = "an array") const;

  // Rejects a key of `object` that is not in `allowed`, suggesting the
  // closest valid key. `misplaced(key)`, if given, may return a better
  // explanation for a key that is valid elsewhere (an adrc key under an
  // open-loop controller) than "unknown key".
  void CheckKeys(
      const JsonNode& object, std::span<const std::string_view> allowed,
      const std::function<std::optional<std::string>(std::string_view)>& misplaced = nullptr) const;
  // Fails unless `key` is present.
  void Require(const JsonNode& object, std::string_view key) const;

  double Number(const JsonNode& node, double fallback, Bound bound = Bound::kAny) const;
  // `n` numbers; with `scalar_ok`, one number stands for all n.
  Eigen::VectorXd Numbers(const JsonNode& node, const Eigen::VectorXd& fallback, int n,
                          Bound bound = Bound::kAny, bool scalar_ok = false) const;
  Eigen::Vector3d Vector3(const JsonNode& node, const Eigen::Vector3d& fallback,
                          Bound bound = Bound::kAny, bool scalar_ok = false) const;
  // An integer in [minimum, maximum] (a JSON number with a fraction or
  // exponent is not an integer here: 3.0 is rejected, so a seed is never
  // rounded). The range is checked on the 64-bit value as written, so a
  // result stored in an int never wraps: the default maximum is INT_MAX.
  long long Integer(const JsonNode& node, long long fallback, long long minimum,
                    long long maximum = std::numeric_limits<int>::max()) const;
  std::uint64_t Seed(const JsonNode& node, std::uint64_t fallback) const;
  bool Bool(const JsonNode& node, bool fallback) const;
  std::string String(const JsonNode& node, std::string fallback) const;
  // The index of the node's string among `values` (exact, case-sensitive).
  int Choice(const JsonNode& node, std::span<const std::string_view> values, int fallback) const;

  // "a number > 0" and friends, for composing messages.
  static std::string Describe(Bound bound);
  // Empty when `x` satisfies `bound`, else "must be > 0" and friends.
  static std::string Violation(double x, Bound bound);

 private:
  // Whether the node holds a value; null counts as absent for an object
  // member and fails for an array element.
  bool Given(const JsonNode& node) const;
  double CheckedNumber(const JsonNode& node, Bound bound, std::string_view expected) const;

  std::string source_;
};

}  // namespace usvtune
