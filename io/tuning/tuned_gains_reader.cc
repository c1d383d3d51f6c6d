#include "io/tuning/tuned_gains_reader.h"

#include <array>
#include <filesystem>

#include "io/config_reader.h"
#include "io/json_reader.h"
#include "io/tuning/tune_results_writer.h"

namespace usvtune {
namespace {

// The six observers in ObserverKind order, then the PID.
constexpr std::array<std::string_view, 7> kVariants = {"LESO",  "GESO",  "HESO", "NLESO",
                                                       "NGESO", "NHESO", "PID"};

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

TunedGains ReadTunedGainsText(std::string_view text, const std::string& source) {
  const nlohmann::json doc = ParseJsonStrict(text, source);
  const JsonReader r(source);
  const JsonNode root = r.Root(doc);
  r.ExpectObject(root, "an object (the file `usvtune tune --out` writes)");
  // Files written before kind and version existed have neither and are read
  // as version 1; a file that names another kind or version is refused.
  const JsonNode kind = r.Child(root, "kind");
  if (kind.present() && !(kind.value->is_string() && *kind.value == kTuneResultsKind))
    r.Fail(kind.path, JsonReader::Show(*kind.value) + ": expected " +
                          JsonReader::Quote(kTuneResultsKind) +
                          " (the file `usvtune tune --out` writes)");
  const JsonNode version = r.Child(root, "version");
  if (version.present() &&
      !(version.value->is_number_integer() && *version.value == kTuneResultsVersion))
    r.Fail(version.path, JsonReader::Show(*version.value) +
                             ": this usvtune reads tune results of version " +
                             std::to_string(kTuneResultsVersion));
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
    const int index = r.Choice(r.Child(v, "observer"), kVariants, 0);
    const ControllerVariant kind = index == 6
                                       ? ControllerVariant::Pid()
                                       : ControllerVariant::Adrc(static_cast<ObserverKind>(index));
    if (out.by_variant.count(kind))
      r.Fail(v.path.Key("observer"), std::string("\"") + kind.name() + "\" is listed twice");
    const JsonNode g = r.Child(v, "gains");
    r.ExpectObject(g);
    const Eigen::Vector3d none = Eigen::Vector3d::Ones();
    const auto read = [&](const char* key) {
      return ToArray(r.Vector3(r.Child(g, key), none, Bound::kPositive, true));
    };
    Gains gains;
    gains.omega0 = gains.omegad = gains.omegaf = ToArray(none);
    if (kind.is_pid()) {
      // (15.4): ωc and the derivative filter ωf.
      r.Require(g, "omegac");
      r.Require(g, "omegaf");
      gains.omegac = read("omegac");
      gains.omegaf = read("omegaf");
    } else {
      r.Require(g, "omega0");
      r.Require(g, "omegac");
      gains.omega0 = read("omega0");
      gains.omegac = read("omegac");
      if (kind.has_omegad()) r.Require(g, "omegad");
      gains.omegad = read("omegad");
    }
    out.by_variant[kind] = gains;
    out.has_omegad[kind] = kind.has_omegad();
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
