#include "io/export/hull_params_reader.h"

#include "io/config_reader.h"
#include "io/json_reader.h"

namespace usvtune {

HullParams LoadHullParams(const std::string& path) {
  const nlohmann::json doc = ParseJsonStrict(ReadConfigFileText(path, "hull"), path);
  const JsonReader h(path);
  const JsonNode root = h.Root(doc);
  h.ExpectObject(root, "an object (a hull.json written by usvtune identify)");
  h.Require(root, "params");
  const JsonNode hp = h.Child(root, "params");
  h.ExpectObject(hp, "an object of hull coefficients (m11, …, Nrr)");
  h.CheckKeys(hp, HullParams::kNames);
  HullParams out{};
  for (int i = 0; i < HullParams::kSize; ++i) {
    const JsonNode v = h.Child(hp, HullParams::kNames[i]);
    h.Require(hp, HullParams::kNames[i]);
    out[i] = h.Number(v, 0.0, Bound::kPositive);
  }
  return out;
}

}  // namespace usvtune
