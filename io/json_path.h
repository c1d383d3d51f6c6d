// Where a value sits in a JSON document, and the one error type that config
// reading throws. Every message about user input names the file and the
// path of the offending value, so that a user can find it without reading
// the code (STYLE.md "Options, results, errors": throw at boundaries, with
// the value and the rule it broke).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace usvtune {

// A location such as `controller.omega0` or `disturbance[0].amplitude[2]`.
// The empty path is the document root ("top level" in messages).
class JsonPath {
 public:
  JsonPath() = default;

  JsonPath Key(std::string_view key) const;
  JsonPath Index(std::size_t index) const;

  bool root() const { return text_.empty(); }
  // The path ends in an index: the value is an array element, where null
  // cannot mean "not given" (an array has no default per element).
  bool element() const { return element_; }
  // This path, or a path below it (`a.b` is within `a` and `a`, not `ab`).
  bool Within(const JsonPath& prefix) const;
  const std::string& str() const { return text_; }
  // "top level" for the root, the path otherwise.
  std::string Describe() const { return root() ? "top level" : text_; }

 private:
  JsonPath(std::string text, bool element) : text_(std::move(text)), element_(element) {}
  std::string text_;
  bool element_ = false;
};

// `text` with each control character (U+0000–U+001F, U+007F) written as a
// JSON escape (\n, \t, \u0000, …); other bytes unchanged.
std::string EscapeControl(std::string_view text);

// `s` between double quotes, as messages show a user's name or label (not
// JSON-escaped: ConfigError escapes control characters for the whole line).
std::string Quoted(std::string_view s);

// A problem with user-supplied configuration: bad JSON, a bad key or
// value, a bad --set, or an input file the config refers to. The CLI maps
// it to exit status 2.
class ConfigError : public std::runtime_error {
 public:
  // Control characters in `what` (from a key or a file name, e.g. "\u0000")
  // are escaped, so that what() is one line and a NUL does not end it early.
  explicit ConfigError(const std::string& what) : std::runtime_error(EscapeControl(what)) {}

  // "<source>: <path>: <what>", or "<source>: <what>" at the root.
  static ConfigError At(std::string_view source, const JsonPath& path, std::string_view what);
};

}  // namespace usvtune
