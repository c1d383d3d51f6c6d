#include "io/verification/verify_config_reader.h"

#include <array>
#include <cmath>
#include <variant>

#include "io/json_reader.h"
#include "io/verification/hull_distribution_reader.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::array<std::string_view, 2> kModels = {"nominal", "drawn"};
constexpr std::array<std::string_view, 2> kKinds = {"uniform", "normal"};
constexpr std::array<std::string_view, 2> kUniformKeys = {"type", "range"};
constexpr std::array<std::string_view, 3> kNormalKeys = {"type", "mean", "std"};
constexpr std::array<std::string_view, 11> kKeys = {"samples",
                                                    "seed",
                                                    "controller_model",
                                                    "hull",
                                                    "plant_scale",
                                                    "disturbance_amplitude",
                                                    "disturbance_frequency",
                                                    "disturbance_direction",
                                                    "wave_height",
                                                    "noise_level",
                                                    "b0"};

using Field = std::optional<Distribution> UncertaintySpec::*;
constexpr std::array<std::pair<std::string_view, Field>, 7> kDistributions = {{
    {"plant_scale", &UncertaintySpec::plant_scale},
    {"disturbance_amplitude", &UncertaintySpec::disturbance_amplitude},
    {"disturbance_frequency", &UncertaintySpec::disturbance_frequency},
    {"disturbance_direction", &UncertaintySpec::disturbance_direction},
    {"wave_height", &UncertaintySpec::wave_height},
    {"noise_level", &UncertaintySpec::noise_level},
    {"b0", &UncertaintySpec::b0},
}};

class UncertaintyReader {
 public:
  UncertaintyReader(const JsonReader& reader, const fs::path& base_dir)
      : r_(reader), base_dir_(base_dir) {}

  void Read(const JsonNode& node, UncertaintySection* out) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kKeys);
    UncertaintySpec& s = out->spec;
    json& res = out->resolved = json::object();
    s.samples = static_cast<long>(r_.Integer(r_.Child(node, "samples"), s.samples, 1, kMaxSamples));
    s.seed = r_.Seed(r_.Child(node, "seed"), s.seed);
    s.controller_model = static_cast<UncertaintySpec::ControllerModel>(
        r_.Choice(r_.Child(node, "controller_model"), kModels, 0));
    res["samples"] = s.samples;
    res["seed"] = s.seed;
    res["controller_model"] = kModels[static_cast<int>(s.controller_model)];
    if (const JsonNode h = r_.Child(node, "hull"); h.present()) ReadHull(h, out);
    for (const auto& [key, field] : kDistributions) {
      const JsonNode d = r_.Child(node, key);
      if (!d.present()) continue;
      s.*field = ReadDistribution(d, key != "disturbance_direction");
      const Distribution& x = *(s.*field);
      res[std::string(key)] = x.kind == Distribution::Kind::kUniform
                                  ? json{{"type", "uniform"}, {"range", {x.a, x.b}}}
                                  : json{{"type", "normal"}, {"mean", x.a}, {"std", x.b}};
    }
  }

 private:
  void ReadHull(const JsonNode& h, UncertaintySection* out) {
    const fs::path p(r_.String(h, ""));
    if (p.empty()) r_.Fail(h.path, "\"\" must name a hull.json");
    const fs::path file = p.is_absolute() ? p : (base_dir_ / p).lexically_normal();
    out->input_files.push_back({"the uncertainty.hull file", file.string()});
    try {
      out->spec.hull = LoadHullDistributionFile(file.string());
    } catch (const ConfigError& e) {
      r_.Fail(h.path, e.what());
    }
    out->resolved["hull"] = fs::absolute(file).string();
  }

  Distribution ReadDistribution(const JsonNode& d, bool scale) const {
    r_.ExpectObject(d,
                    "an object {\"type\": \"uniform\", \"range\": [lo, hi]} or "
                    "{\"type\": \"normal\", \"mean\": m, \"std\": s}");
    r_.Require(d, "type");
    Distribution x;
    x.kind = static_cast<Distribution::Kind>(r_.Choice(r_.Child(d, "type"), kKinds, 0));
    const Bound positive = scale ? Bound::kPositive : Bound::kAny;
    if (x.kind == Distribution::Kind::kUniform) {
      r_.CheckKeys(d, kUniformKeys);
      r_.Require(d, "range");
      const JsonNode range = r_.Child(d, "range");
      const Eigen::VectorXd v = r_.Numbers(range, Eigen::VectorXd(), 2, positive);
      if (v[0] > v[1]) r_.Fail(range.path, JsonReader::Show(*range.value) + ": lo must be <= hi");
      x.a = v[0];
      x.b = v[1];
    } else {
      r_.CheckKeys(d, kNormalKeys);
      r_.Require(d, "mean");
      r_.Require(d, "std");
      x.a = r_.Number(r_.Child(d, "mean"), 0.0, positive);
      x.b = r_.Number(r_.Child(d, "std"), 0.0, Bound::kNonNegative);
    }
    return x;
  }

  const JsonReader& r_;
  fs::path base_dir_;
};

// The variant's tuned ω0, ωc (and ωd), or the PID's ωc and ωf, into the
// document's controller.
void ApplyGains(const TunedGains& tuned, ControllerVariant kind, json* doc) {
  const auto it = tuned.by_variant.find(kind);
  if (it == tuned.by_variant.end()) {
    std::string have;
    for (const auto& [k, g] : tuned.by_variant)
      have += (have.empty() ? "" : ", ") + std::string(k.name());
    throw ConfigError(tuned.source + ": no tuned gains for " + kind.name() + "; the file holds " +
                      (have.empty() ? "none" : have));
  }
  json& ctl = (*doc)["controller"];
  if (kind.is_pid()) {
    for (const char* key : {"kp", "ki", "kd", "tt"}) ctl.erase(key);  // (15.4) from ωc
    ctl["omegac"] = it->second.omegac;
    ctl["omegaf"] = it->second.omegaf;
    return;
  }
  ctl["omega0"] = it->second.omega0;
  ctl["omegac"] = it->second.omegac;
  if (kind.has_omegad()) ctl["omegad"] = it->second.omegad;
}

// The controller object for `type` ("adrc" or "pid"), keeping what both
// kinds share (mapping, feedforward, limits) when the type changes.
void SetControllerType(const std::string& type, json* ctl) {
  if (ctl->value("type", std::string("adrc")) == type) return;
  json out = {{"type", type}};
  for (const char* key : {"mapping", "feedforward", "tau_max", "tau_rate_max"})
    if (ctl->contains(key)) out[key] = (*ctl)[key];
  *ctl = std::move(out);
}

json ScenarioDocument(const json& document, const std::string& source, const fs::path& base_dir,
                      const VerifyConfigOptions& options) {
  json doc = document;
  doc.erase("uncertainty");
  if (options.variant) {
    const std::optional<ControllerVariant> v = ParseControllerVariant(*options.variant);
    if (!v)
      throw ConfigError("--variant: \"" + *options.variant +
                        "\" is not one of LESO, GESO, HESO, NLESO, NGESO, NHESO, PID");
    if (!doc.contains("controller") || !doc["controller"].is_object())
      doc["controller"] = json::object();
    SetControllerType(v->is_pid() ? "pid" : "adrc", &doc["controller"]);
    if (!v->is_pid()) doc["controller"]["observer"] = *options.variant;
  }
  if (!options.tuned) return doc;
  // The config's own directory: its params_file and input_csv are read here too.
  const LoadedConfig plain = ReadConfig(doc, source, base_dir);
  const ControllerOptions& c = plain.scenario.controller;
  if (c.type == ControllerOptions::Type::kOpenLoop)
    throw ConfigError(source +
                      ": controller.type: --gains needs an \"adrc\" or \"pid\" controller");
  ApplyGains(*options.tuned,
             c.type == ControllerOptions::Type::kPid ? ControllerVariant::Pid()
                                                     : ControllerVariant::Adrc(c.adrc.observer),
             &doc);
  return doc;
}

}  // namespace

UncertaintySection ReadUncertaintySection(const JsonReader& reader, const JsonNode& node,
                                          const fs::path& base_dir) {
  UncertaintySection out;
  UncertaintyReader(reader, base_dir).Read(node, &out);
  return out;
}

VerifyConfig LoadVerifyConfigText(std::string_view text, const std::string& source,
                                  const fs::path& base_dir, const VerifyConfigOptions& options) {
  json document = ParseJsonStrict(text, source);
  if (!document.is_object()) throw ConfigError(source + ": must be a JSON object (a config)");
  if (options.samples) {
    if (!document.contains("uncertainty") || document["uncertainty"].is_null())
      document["uncertainty"] = json::object();
    if (document["uncertainty"].is_object()) document["uncertainty"]["samples"] = *options.samples;
  }
  VerifyConfig out;
  const JsonReader r(source);
  const JsonNode u = r.Child(r.Root(document), "uncertainty");
  if (!u.present()) r.Fail(u.path, "missing: a verify config needs an \"uncertainty\" section");
  UncertaintySection section = ReadUncertaintySection(r, u, base_dir);
  out.uncertainty = section.spec;
  out.resolved_uncertainty = std::move(section.resolved);
  out.input_files = std::move(section.input_files);
  out.scenario =
      ReadConfig(ScenarioDocument(document, source, base_dir, options), source, base_dir);
  std::string error;
  if (!out.uncertainty.IsValid(&error)) throw ConfigError(source + ": uncertainty." + error);
  out.input_files.insert(out.input_files.end(), out.scenario.input_files.begin(),
                         out.scenario.input_files.end());
  return out;
}

VerifyConfig LoadVerifyConfigFile(const std::string& path, const VerifyConfigOptions& options) {
  VerifyConfig c =
      LoadVerifyConfigText(ReadConfigFileText(path), path, fs::path(path).parent_path(), options);
  c.input_files.insert(c.input_files.begin(), {"the config file", path});
  return c;
}

namespace {

json Vec(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

void WriteDisturbance(const DisturbanceTerm& term, json* d) {
  std::visit(
      [&](const auto& t) {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, BiasDisturbance>) {
          (*d)["value"] = Vec(t.value);
        } else if constexpr (std::is_same_v<T, SinusoidDisturbance>) {
          (*d)["amplitude"] = Vec(t.amplitude);
          (*d)["omega"] = Vec(t.omega);
        } else if constexpr (std::is_same_v<T, PolynomialDisturbance>) {
          (*d)["d0"] = Vec(t.d0);
          (*d)["d1"] = Vec(t.d1);
          (*d)["d2"] = Vec(t.d2);
        } else if constexpr (std::is_same_v<T, WindOptions>) {
          (*d)["speed"] = t.speed_m_s;
          (*d)["direction"] = t.direction_rad;
        } else {
          (*d)["hs"] = t.hs_m;
          (*d)["tp"] = t.tp_s;
          (*d)["direction"] = t.direction_rad;
          (*d)["gain"] = Vec(t.gain);
          (*d)["seed"] = t.seed;
        }
      },
      term);
}

}  // namespace

json DrawnScenarioConfig(const LoadedConfig& base, const Scenario& draw) {
  json c = base.resolved;
  json& v = c["vessel"];
  v.erase("params_file");
  for (int i = 0; i < HullParams::kSize; ++i) {
    const std::string name(HullParams::kNames[i]);
    v["params"][name] = draw.nominal[i];
    v["plant_scale"][name] = draw.plant[i] / draw.nominal[i];
  }
  for (std::size_t i = 0; i < draw.disturbances.size(); ++i)
    WriteDisturbance(draw.disturbances[i], &c["disturbance"][i]);
  c["noise"] = {{"std", Vec(draw.noise.std)}, {"seed", draw.noise.seed}};
  if (draw.controller.type == ControllerOptions::Type::kAdrc)
    c["controller"]["b0"] = draw.controller.adrc.b0;
  return c;
}

}  // namespace usvtune
