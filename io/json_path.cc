#include "io/json_path.h"

namespace usvtune {

JsonPath JsonPath::Key(std::string_view key) const {
  return JsonPath(root() ? std::string(key) : text_ + "." + std::string(key));
}

JsonPath JsonPath::Index(std::size_t index) const {
  return JsonPath(text_ + "[" + std::to_string(index) + "]");
}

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
