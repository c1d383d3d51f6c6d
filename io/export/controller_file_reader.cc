#include "io/export/controller_file_reader.h"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "io/config_reader.h"
#include "io/export/controller_json_writer.h"
#include "io/export/export_text.h"
#include "io/json_path.h"
#include "io/json_reader.h"

namespace usvtune {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw ConfigError(source_ + ": " + (path.empty() ? "" : path + ": ") + what);
  }

  // Exactly the keys `keys`, each present.
  void Keys(const json& obj, const std::string& path, std::initializer_list<const char*> keys,
            std::initializer_list<const char*> optional = {}) const {
    if (!obj.is_object()) Fail(path, JsonReader::Show(obj) + " must be an object");
    for (const char* k : keys)
      if (!obj.contains(k)) Fail(path, std::string("missing key \"") + k + "\"");
    for (const auto& [k, v] : obj.items()) {
      bool known = false;
      for (const char* a : keys) known |= k == a;
      for (const char* a : optional) known |= k == a;
      if (!known)
        Fail(path, "unknown key " + JsonReader::Quote(k) + " (a controller file of version " +
                       std::to_string(kControllerFileVersion) + " has no such key)");
    }
  }

  static std::string Sub(const std::string& path, const char* key) {
    return path.empty() ? key : path + "." + key;
  }

  double Number(const json& obj, const std::string& path, const char* key) const {
    const json& v = obj.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      Fail(Sub(path, key), JsonReader::Show(v) + " must be a finite number");
    return v.get<double>();
  }
  int Integer(const json& obj, const std::string& path, const char* key) const {
    const json& v = obj.at(key);
    if (!v.is_number_integer()) Fail(Sub(path, key), JsonReader::Show(v) + " must be an integer");
    const auto i = v.get<long long>();
    if (i < 0 || i > runtime::kMaxStates)
      Fail(Sub(path, key),
           JsonReader::Show(v) + " must be in 0 … " + std::to_string(runtime::kMaxStates));
    return static_cast<int>(i);
  }
  bool Bool(const json& obj, const std::string& path, const char* key) const {
    const json& v = obj.at(key);
    if (!v.is_boolean()) Fail(Sub(path, key), JsonReader::Show(v) + " must be true or false");
    return v.get<bool>();
  }
  std::string String(const json& obj, const std::string& path, const char* key) const {
    const json& v = obj.at(key);
    if (!v.is_string()) Fail(Sub(path, key), JsonReader::Show(v) + " must be a string");
    return v.get<std::string>();
  }
  void Vector(const json& v, const std::string& path, int n, double* out) const {
    if (!v.is_array())
      Fail(path, JsonReader::Show(v) + " must be an array of " + std::to_string(n) + " numbers");
    if (static_cast<int>(v.size()) != n)
      Fail(path, "has " + std::to_string(v.size()) + " entries, expected n = " + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      const json& e = v[static_cast<std::size_t>(i)];
      if (!e.is_number() || !std::isfinite(e.get<double>()))
        Fail(path + "[" + std::to_string(i) + "]",
             JsonReader::Show(e) + " must be a finite number");
      out[i] = e.get<double>();
    }
  }

 private:
  std::string source_;
};

void ReadObserver(const Reader& r, const json& o, const std::string& path,
                  runtime::ObserverParams<double>* ob) {
  r.Keys(
      o, path,
      {"form", "n", "Ad", "Bd", "L", "output_index", "p_index", "v_index", "f_index", "integral"});
  const std::string form = r.String(o, path, "form");
  if (form == "current")
    ob->form = runtime::ObserverForm::kCurrent;
  else if (form == "predictive")
    ob->form = runtime::ObserverForm::kPredictive;
  else
    r.Fail(path + ".form", JsonReader::Quote(form) + " must be \"current\" or \"predictive\"");
  ob->n = r.Integer(o, path, "n");
  if (ob->n < 1) r.Fail(path + ".n", "must be in 1 … " + std::to_string(runtime::kMaxStates));
  const json& ad = o.at("Ad");
  if (!ad.is_array() || static_cast<int>(ad.size()) != ob->n)
    r.Fail(path + ".Ad", "must be an array of n = " + std::to_string(ob->n) + " rows");
  for (int i = 0; i < ob->n; ++i)
    r.Vector(ad[static_cast<std::size_t>(i)], path + ".Ad[" + std::to_string(i) + "]", ob->n,
             ob->Ad[i]);
  r.Vector(o.at("Bd"), path + ".Bd", ob->n, ob->Bd);
  r.Vector(o.at("L"), path + ".L", ob->n, ob->L);
  int* idx[4] = {&ob->output_index, &ob->p_index, &ob->v_index, &ob->f_index};
  const char* names[4] = {"output_index", "p_index", "v_index", "f_index"};
  for (int k = 0; k < 4; ++k) {
    *idx[k] = r.Integer(o, path, names[k]);
    if (*idx[k] >= ob->n)
      r.Fail(Reader::Sub(path, names[k]),
             std::to_string(*idx[k]) + " must be < n = " + std::to_string(ob->n));
  }
  ob->integral = r.Bool(o, path, "integral");
}

}  // namespace

ControllerFile ReadControllerText(std::string_view text, const std::string& source) {
  const json doc = ParseJsonStrict(text, source);
  const Reader r(source);
  if (!doc.is_object()) r.Fail("", "must be a JSON object (a usvtune controller file)");
  // Kind and version first: a tuned-gains file or a config given by
  // mistake should say so, not list its keys as unknown.
  if (!doc.contains("kind") || doc["kind"] != kControllerFileKind)
    r.Fail("kind", (doc.contains("kind") ? JsonReader::Show(doc["kind"]) : std::string("missing")) +
                       ": expected \"" + kControllerFileKind +
                       "\" (a file written by usvtune export --format json)");
  if (!doc.contains("version") || doc["version"] != kControllerFileVersion)
    r.Fail("version",
           (doc.contains("version") ? JsonReader::Show(doc["version"]) : std::string("missing")) +
               ": this usvtune reads controller files of version " +
               std::to_string(kControllerFileVersion));
  r.Keys(doc, "", {"kind", "version", "source", "variant", "Ts", "mapping", "channels"}, {"hull"});
  ControllerFile out;
  out.source = r.String(doc, "", "source");
  out.variant = r.String(doc, "", "variant");
  runtime::AdrcParams<double>& p = out.params;
  p.Ts = r.Number(doc, "", "Ts");
  const std::string mapping = r.String(doc, "", "mapping");
  if (mapping == "rotated")
    p.mapping = runtime::InputMapping::kRotated;
  else if (mapping == "diagonal")
    p.mapping = runtime::InputMapping::kDiagonal;
  else
    r.Fail("mapping", JsonReader::Quote(mapping) + " must be \"rotated\" or \"diagonal\"");
  const json& chs = doc["channels"];
  if (!chs.is_array() || chs.size() != runtime::kChannels)
    r.Fail("channels", "must be an array of 3 channels (x, y, psi)");
  if (doc.contains("hull") && !doc["hull"].is_object()) r.Fail("hull", "must be an object");
  for (int c = 0; c < runtime::kChannels; ++c) {
    const std::string path = "channels[" + std::to_string(c) + "]";
    const json& j = chs[static_cast<std::size_t>(c)];
    r.Keys(j, path,
           {"name", "observer", "kp", "kd", "b0", "feedforward", "mass", "saturate", "tau_max",
            "rate_limit", "tau_rate_max"});
    if (r.String(j, path, "name") != kExportChannelNames[c])
      r.Fail(path + ".name", JsonReader::Show(j["name"]) + " must be \"" +
                                 std::string(kExportChannelNames[c]) +
                                 "\" (channels are x, y, psi)");
    runtime::ChannelParams<double>& ch = p.channel[c];
    ReadObserver(r, j["observer"], path + ".observer", &ch.observer);
    ch.kp = r.Number(j, path, "kp");
    ch.kd = r.Number(j, path, "kd");
    ch.b0 = r.Number(j, path, "b0");
    ch.feedforward = r.Bool(j, path, "feedforward");
    ch.mass = r.Number(j, path, "mass");
    ch.saturate = r.Bool(j, path, "saturate");
    ch.tau_max = r.Number(j, path, "tau_max");
    ch.rate_limit = r.Bool(j, path, "rate_limit");
    ch.tau_rate_max = r.Number(j, path, "tau_rate_max");
  }
  if (const char* why = runtime::ValidateParams(p))
    r.Fail("", std::string("invalid parameters: ") + why);
  return out;
}

ControllerFile LoadControllerFile(const std::string& path) {
  return ReadControllerText(ReadConfigFileText(path, "controller"), path);
}

}  // namespace usvtune
