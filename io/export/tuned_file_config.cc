#include "io/export/tuned_file_config.h"

#include "io/config_reader.h"
#include "io/json_reader.h"

namespace usvtune {

TunedFileConfig LoadTunedFileConfig(const std::string& path) {
  const nlohmann::json doc = ParseJsonStrict(ReadConfigFileText(path, "gains"), path);
  TunedFileConfig out;
  if (!doc.is_object()) return out;  // the gains reader says what is wrong
  if (doc.contains("kind") && doc["kind"].is_string()) out.kind = doc["kind"].get<std::string>();
  if (doc.contains("best") && !doc["best"].is_null()) {
    const nlohmann::json& b = doc["best"];
    if (!b.is_object() || !b.contains("observer") || !b["observer"].is_string())
      throw ConfigError(path + ": best: must be an object with an \"observer\" name");
    out.best = b["observer"].get<std::string>();
  }
  if (doc.contains("best_config") && !doc["best_config"].is_null()) {
    if (!doc["best_config"].is_object())
      throw ConfigError(path + ": best_config: must be a config object");
    out.best_config = doc["best_config"].dump();
  }
  return out;
}

}  // namespace usvtune
