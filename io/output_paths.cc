#include "io/output_paths.h"

#include <cstdio>
#include <filesystem>

namespace usvtune {
namespace {

namespace fs = std::filesystem;

// absolute() first: weakly_canonical leaves a relative path whose first
// component does not exist relative.
fs::path Normalized(const std::string& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) return fs::path(p).lexically_normal();
  fs::path canon = fs::weakly_canonical(abs, ec);
  return ec ? abs.lexically_normal() : canon;
}

}  // namespace

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return Normalized(a) == Normalized(b);
}

bool InsideDirectory(const std::string& path, const std::string& dir) {
  const fs::path p = Normalized(path), d = Normalized(dir);
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) break;  // a trailing separator ends the directory (and p may have ended)
    if (pi == p.end() || *pi != *di) return false;
  }
  return true;
}

std::optional<std::string> FindOutputClash(std::span<const NamedPath> outputs,
                                           std::span<const NamedPath> inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty()) continue;
    for (const NamedPath& in : inputs)
      if (!in.path.empty() && SameFile(out.path, in.path))
        return out.role + " " + out.path + " is " + in.role + " (" + in.path +
               "): it would be overwritten";
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (!outputs[j].path.empty() && SameFile(out.path, outputs[j].path))
        return out.role + " and " + outputs[j].role + " name the same file: " + out.path;
  }
  return std::nullopt;
}

std::optional<std::string> FindInputInsideOutputDirectory(const NamedPath& dir,
                                                          std::span<const NamedPath> inputs) {
  if (dir.path.empty()) return std::nullopt;
  for (const NamedPath& in : inputs)
    if (!in.path.empty() && InsideDirectory(in.path, dir.path))
      return in.role + " (" + in.path + ") lies inside " + dir.role + " " + dir.path +
             ", which is replaced as a whole";
  return std::nullopt;
}

namespace {

// Length of the well-formed UTF-8 sequence at s[i] (Unicode 15 table 3-7:
// no overlong forms, no surrogates, nothing above U+10FFFF), or 0.
std::size_t Utf8SequenceAt(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const std::size_t left = s.size() - i;
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  const auto cont = [&](std::size_t k, unsigned char lo = 0x80, unsigned char hi = 0xBF) {
    return k < left && b(k) >= lo && b(k) <= hi;
  };
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
  if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) return cont(1) && cont(2) ? 3 : 0;
  if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;
  if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
  if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
  if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
  return 0;
}

template <typename Json>
std::optional<std::string> FindNonUtf8In(const Json& j, const std::string& path) {
  const auto at = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (j.is_string()) {
    const std::string& text = j.template get_ref<const std::string&>();
    if (!IsValidUtf8(text)) return path + " \"" + ShowBytes(text) + "\"";
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      // Built by append: GCC 12 reports a false -Wrestrict for "…" + std::string&& here.
      if (!IsValidUtf8(it.key()))
        return at(std::string("\"").append(ShowBytes(it.key())).append("\" (a key)"));
      if (auto bad = FindNonUtf8In(it.value(), at(it.key()))) return bad;
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto bad = FindNonUtf8In(j[i], path + "[" + std::to_string(i) + "]")) return bad;
  }
  return std::nullopt;
}

}  // namespace

bool IsValidUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = Utf8SequenceAt(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string ShowBytes(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (const std::size_t n = Utf8SequenceAt(s, i)) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(s[i]));
      out += hex;
      ++i;
    }
  }
  return out;
}

std::optional<std::string> FindNonUtf8(std::span<const NamedPath> texts) {
  for (const NamedPath& t : texts)
    if (!IsValidUtf8(t.path)) return t.role + " \"" + ShowBytes(t.path) + "\"";
  return std::nullopt;
}

std::optional<std::string> FindNonUtf8(const nlohmann::json& doc, const std::string& role) {
  if (auto bad = FindNonUtf8In(doc, "")) return role + ": " + *bad;
  return std::nullopt;
}

std::optional<std::string> FindNonUtf8(const nlohmann::ordered_json& doc, const std::string& role) {
  if (auto bad = FindNonUtf8In(doc, "")) return role + ": " + *bad;
  return std::nullopt;
}

}  // namespace usvtune
