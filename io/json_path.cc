#include "io/json_path.h"

namespace usvtune {

JsonPath JsonPath::Key(std::string_view key) const {
  return JsonPath(root() ? std::string(key) : text_ + "." + std::string(key), false);
}

JsonPath JsonPath::Index(std::size_t index) const {
  return JsonPath(text_ + "[" + std::to_string(index) + "]", true);
}

bool JsonPath::Within(const JsonPath& prefix) const {
  if (prefix.root()) return true;
  if (text_.size() < prefix.text_.size() || text_.compare(0, prefix.text_.size(), prefix.text_))
    return false;
  return text_.size() == prefix.text_.size() || text_[prefix.text_.size()] == '.' ||
         text_[prefix.text_.size()] == '[';
}

std::string EscapeControl(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\u00";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

std::string Quoted(std::string_view s) { return std::string("\"").append(s).append("\""); }

ConfigError ConfigError::At(std::string_view source, const JsonPath& path, std::string_view what) {
  std::string msg(source);
  msg += ": ";
  if (!path.root()) {
    msg += path.str();
    msg += ": ";
  }
  msg += what;
  return ConfigError(msg);
}

}  // namespace usvtune
