// Strict, path-aware reading of a JSON document (the config schema of
// docs/config_reference.md is written with these): every value is checked
// for type and range, every object for unknown keys, and each failure
// throws a ConfigError that names the file, the path, the value and the
// rule, e.g.
//
//   paper.json: controller.omega0: "ten" must be a number > 0 or an array of 3 numbers
//   paper.json: unknown key "controler" at top level; did you mean "controller"?
//
// JSON null anywhere means "not given": the default applies. That lets
// `--set key=null` undo a key without editing the file.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "io/json_path.h"

namespace usvtune {

// Parses `text`, rejecting duplicate keys (the JSON standard leaves them
// undefined and nlohmann would keep the last one silently). Syntax errors
// become "<source>:<line>:<column>: invalid JSON: …".
nlohmann::json ParseJsonStrict(std::string_view text, std::string_view source);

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

  // The value shown in messages: its JSON text, shortened when long.
  static std::string Show(const nlohmann::json& value);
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
  // An integer >= minimum (a JSON number with a fraction or exponent is
  // not an integer here: 3.0 is rejected, so a seed is never rounded).
  long long Integer(const JsonNode& node, long long fallback, long long minimum) const;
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
  double CheckedNumber(const JsonNode& node, Bound bound, std::string_view expected) const;

  std::string source_;
};

}  // namespace usvtune
