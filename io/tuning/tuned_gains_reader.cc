#include "io/tuning/tuned_gains_reader.h"

#include <array>
#include <filesystem>

#include "io/config_reader.h"
#include "io/json_reader.h"

namespace usvtune {
namespace {

constexpr std::array<std::string_view, 6> kObservers = {"LESO",  "GESO",  "HESO",
                                                        "NLESO", "NGESO", "NHESO"};

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

TunedGains ReadTunedGainsText(std::string_view text, const std::string& source) {
  const nlohmann::json doc = ParseJsonStrict(text, source);
  const JsonReader r(source);
  const JsonNode root = r.Root(doc);
  r.ExpectObject(root, "an object (the file `usvtune tune --out` writes)");
  r.Require(root, "variants");
  const JsonNode list = r.Child(root, "variants");
  r.ExpectArray(list, "an array of tuned variants");
  if (list.value->empty()) r.Fail(list.path, "holds no tuned variant");
  TunedGains out;
  out.source = source;
  for (std::size_t i = 0; i < list.value->size(); ++i) {
    const JsonNode v{&(*list.value)[i], list.path.Index(i)};
    r.ExpectObject(v);
    r.Require(v, "observer");
    r.Require(v, "gains");
    const auto kind = static_cast<ObserverKind>(r.Choice(r.Child(v, "observer"), kObservers, 0));
    if (out.by_variant.count(kind))
      r.Fail(v.path.Key("observer"), std::string("\"") + ObserverName(kind) + "\" is listed twice");
    const JsonNode g = r.Child(v, "gains");
    r.ExpectObject(g);
    r.Require(g, "omega0");
    r.Require(g, "omegac");
    const Eigen::Vector3d none = Eigen::Vector3d::Ones();
    Gains gains;
    gains.omega0 = ToArray(r.Vector3(r.Child(g, "omega0"), none, Bound::kPositive, true));
    gains.omegac = ToArray(r.Vector3(r.Child(g, "omegac"), none, Bound::kPositive, true));
    const bool harmonic = IsHarmonicVariant(kind);
    if (harmonic) r.Require(g, "omegad");
    gains.omegad = ToArray(r.Vector3(r.Child(g, "omegad"), none, Bound::kPositive, true));
    out.by_variant[kind] = gains;
    out.has_omegad[kind] = harmonic;
  }
  return out;
}

TunedGains LoadTunedGainsFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw ConfigError(path +
                      ": no such gains file (--gains expects the file `usvtune tune --out` wrote)");
  return ReadTunedGainsText(ReadConfigFileText(path), path);
}

}  // namespace usvtune
