#include "io/hull_params_file.h"

#include "io/config_reader.h"
#include "io/json_reader.h"

namespace usvtune {

HullParams ReadHullParamsFile(const std::string& path, const HullParams* defaults) {
  const nlohmann::json doc = ParseJsonStrict(ReadConfigFileText(path, "hull"), path);
  const JsonReader h(path);
  const JsonNode root = h.Root(doc);
  h.ExpectObject(root, "an object (a hull.json written by usvtune identify)");
  h.Require(root, "params");
  const JsonNode hp = h.Child(root, "params");
  h.ExpectObject(hp, "an object of hull coefficients (m11, …, Nrr)");
  h.CheckKeys(hp, HullParams::kNames);
  HullParams out = defaults ? *defaults : HullParams{};
  for (int i = 0; i < HullParams::kSize; ++i) {
    if (!defaults) h.Require(hp, HullParams::kNames[i]);
    out[i] = h.Number(h.Child(hp, HullParams::kNames[i]), out[i], Bound::kPositive);
  }
  return out;
}

}  // namespace usvtune
