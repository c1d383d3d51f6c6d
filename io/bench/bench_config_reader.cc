#include "io/bench/bench_config_reader.h"

#include <algorithm>
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <utility>

#include "io/closest_match.h"
#include "io/config_overrides.h"
#include "io/config_reader.h"
#include "io/integer_limits.h"
#include "io/json_reader.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::array<std::string_view, 7> kTopKeys = {"base",      "gains",   "variants", "threads",
                                                      "scenarios", "studies", "logs"};
constexpr std::array<std::string_view, 4> kScenarioKeys = {"name", "config", "set", "variants"};
constexpr std::array<std::string_view, 2> kVariantKeys = {"name", "controller"};
constexpr std::array<std::string_view, 3> kStudyKeys = {"omega0_sweep", "discretization",
                                                        "harmonic"};
constexpr std::array<std::string_view, 3> kSweepKeys = {"scenario", "omega0", "variants"};
constexpr std::array<std::string_view, 4> kDiscretizationKeys = {"scenario", "Ts", "forms",
                                                                 "variants"};
constexpr std::array<std::string_view, 2> kHarmonicKeys = {"scenarios", "variants"};
constexpr std::array<std::string_view, 1> kGainModes = {"shared"};
// Same order as ObserverKind and ObserverForm.
constexpr std::array<std::string_view, 6> kObservers = {"LESO",  "GESO",  "HESO",
                                                        "NLESO", "NGESO", "NHESO"};
constexpr std::array<std::string_view, 2> kForms = {"current", "predictive"};

struct VariantDef {
  std::string name;
  ObserverKind observer = ObserverKind::kLeso;  // ADRC only
  bool pid = false;                             // the PID baseline (equations.md §15): no observer
  json controller;                              // merged over the scenario's controller
};

// A controller object of another type: only what ADRC and PID share
// (mapping, feedforward, limits) carries over.
void SetControllerType(const std::string& type, json* ctl) {
  if (!ctl->is_object()) *ctl = json::object();
  if (ctl->value("type", std::string("adrc")) == type) return;
  json out = {{"type", type}};
  for (const char* key : {"mapping", "feedforward", "tau_max", "tau_rate_max"})
    if (ctl->contains(key)) out[key] = (*ctl)[key];
  *ctl = std::move(out);
}

struct ScenarioDef {
  std::string name;
  json document;  // base ⊕ config ⊕ set
  // Where each file name in `document` was written (ReadConfig's anchors):
  // the base file's folder, the bench file's, or the working directory.
  std::vector<PathAnchor> anchors;
  std::vector<VariantDef> variants;
};

// The scenario keys that name files (config_reader resolves them), as
// section and key.
constexpr std::pair<std::string_view, std::string_view> kFileKeys[] = {
    {"vessel", "params_file"}, {"controller", "input_csv"}, {"reference", "file"}};

JsonPath KeyPath(std::string_view section, std::string_view key) {
  return JsonPath().Key(section).Key(key);
}

// Whether merging `patch` over a scenario config replaces section.key.
bool Writes(const json& patch, std::string_view section, std::string_view key) {
  if (!patch.is_object()) return false;
  const auto s = patch.find(section);
  return s != patch.end() && (!s->is_object() || s->contains(key));
}

// The folder a relative file name at `key` resolves against.
fs::path AnchorOf(std::span<const PathAnchor> anchors, const JsonPath& key, fs::path fallback) {
  for (const PathAnchor& a : anchors)
    if (key.Within(a.path)) fallback = a.dir;
  return fallback;
}

class BenchReader {
 public:
  // `command_line` anchors the paths that --set wrote into the bench
  // document at the working directory; every other file name resolves
  // against the folder of the file it is written in.
  BenchReader(std::string source, fs::path base_dir, std::vector<PathAnchor> command_line,
              const TunedGains* tuned)
      : r_(source),
        source_(std::move(source)),
        base_dir_(std::move(base_dir)),
        command_line_(std::move(command_line)),
        tuned_(tuned) {}

  BenchConfig Read(const json& document) {
    const JsonNode root = r_.Root(document);
    r_.ExpectObject(root, "an object (a bench config)");
    r_.CheckKeys(root, kTopKeys);
    BenchConfig out;
    out.source = source_;
    r_.Choice(r_.Child(root, "gains"), kGainModes, 0);
    out.gains = tuned_ ? tuned_->source : "shared";
    out.threads = static_cast<int>(r_.Integer(r_.Child(root, "threads"), 0, 0, kMaxThreads));
    out.logs = static_cast<BenchLogs>(
        r_.Choice(r_.Child(root, "logs"), kBenchLogsNames, static_cast<int>(BenchLogs::kDrawn)));

    r_.Require(root, "base");
    const json base = ReadBase(r_.Child(root, "base"));
    const JsonNode variants_node = r_.Child(root, "variants");
    const std::vector<VariantDef> variants =
        variants_node.present() ? ReadVariants(variants_node) : DefaultVariants();
    std::vector<ScenarioDef> scenarios = ReadScenarios(root, base, variants);

    const JsonNode studies = r_.Child(root, "studies");
    r_.ExpectObject(studies);
    r_.CheckKeys(studies, kStudyKeys);
    // The harmonic study adds its variants to its scenarios' main matrix.
    const JsonNode harmonic = r_.Child(studies, "harmonic");
    if (harmonic.present()) ReadHarmonic(harmonic, &scenarios, &out);
    AddMainMatrix(scenarios, &out);
    const std::size_t main_runs = out.runs.size();
    const JsonNode sweep = r_.Child(studies, "omega0_sweep");
    if (sweep.present()) ReadSweep(sweep, scenarios, variants, &out);
    const JsonNode disc = r_.Child(studies, "discretization");
    if (disc.present()) ReadDiscretization(disc, scenarios, variants, &out);
    for (std::size_t i = 0; i < out.runs.size(); ++i)
      out.runs[i].log =
          out.logs == BenchLogs::kAll || (out.logs == BenchLogs::kDrawn && i < main_runs);
    out.inputs = std::move(inputs_);
    return out;
  }

 private:
  std::vector<ScenarioDef> ReadScenarios(const JsonNode& root, const json& base,
                                         const std::vector<VariantDef>& variants) {
    r_.Require(root, "scenarios");
    const JsonNode list = r_.Child(root, "scenarios");
    r_.ExpectArray(list, "an array of scenario objects");
    if (list.value->empty()) r_.Fail(list.path, "needs at least one scenario");
    std::vector<ScenarioDef> scenarios;
    for (std::size_t i = 0; i < list.value->size(); ++i)
      scenarios.push_back(
          ReadScenario({&(*list.value)[i], list.path.Index(i)}, base, variants, scenarios));
    return scenarios;
  }

  // One entry of "scenarios": its name, base ⊕ config ⊕ set, and its variants.
  ScenarioDef ReadScenario(const JsonNode& s, const json& base,
                           const std::vector<VariantDef>& variants,
                           const std::vector<ScenarioDef>& before) {
    if (!s.value->is_object()) r_.Fail(s.path, JsonReader::Show(*s.value) + " must be an object");
    r_.CheckKeys(s, kScenarioKeys);
    r_.Require(s, "name");
    ScenarioDef def;
    def.name = r_.String(r_.Child(s, "name"), "");
    CheckLabel(r_.Child(s, "name"), def.name);
    for (const ScenarioDef& other : before)
      if (other.name == def.name) r_.Fail(s.path.Key("name"), Quoted(def.name) + " is used twice");
    def.document = base;
    const JsonNode config = r_.Child(s, "config");
    r_.ExpectObject(config, "an object merged over the base config");
    if (config.present()) def.document.merge_patch(*config.value);
    const JsonNode set = r_.Child(s, "set");
    r_.ExpectArray(set, "an array of \"path=value\" strings");
    if (set.present()) ApplySets(set, &def.document);
    def.anchors = ScenarioAnchors(config, set);
    const JsonNode own = r_.Child(s, "variants");
    def.variants = own.present() ? ReadVariants(own) : variants;
    return def;
  }

  // A scenario's "set" entries, applied in order; an error names the entry.
  void ApplySets(const JsonNode& set, json* document) const {
    for (std::size_t j = 0; j < set.value->size(); ++j) {
      const JsonNode a{&(*set.value)[j], set.path.Index(j)};
      const std::string text = r_.String(a, "");
      try {
        ApplyOverride(ParseOverride(text), document);
      } catch (const ConfigError& e) {
        r_.Fail(a.path, e.what());
      }
    }
  }

  // The main matrix, scenario by scenario (Read sets which runs log).
  void AddMainMatrix(const std::vector<ScenarioDef>& scenarios, BenchConfig* out) {
    for (const ScenarioDef& s : scenarios) {
      BenchScenarioInfo info;
      info.name = s.name;
      info.first_run = out->runs.size();
      for (const VariantDef& v : s.variants) {
        out->runs.push_back(MakeRun(s, v, nullptr, ""));
        info.variants.push_back(v.name);
      }
      const BenchRun& first = out->runs[info.first_run];
      info.steady_start = first.steady_start;
      info.Ts = first.config.sim.Ts;
      info.noise_std = first.config.noise.std;
      info.form = first.config.controller.adrc.form;
      out->scenarios.push_back(std::move(info));
    }
  }

  // For each file key: the folder of the file that last wrote it, in merge
  // order: the base (its own file, or the bench file when inline), the
  // scenario's config and set (the bench file), and --set (the working
  // directory) at any of those places.
  std::vector<PathAnchor> ScenarioAnchors(const JsonNode& config, const JsonNode& set) const {
    std::vector<PathAnchor> out;
    for (const auto& [section, key] : kFileKeys) {
      const JsonPath k = KeyPath(section, key);
      fs::path dir = base_file_dir_.empty() ? base_dir_ : base_file_dir_;
      dir = AnchorOf(command_line_, JsonPath().Key("base").Key(section).Key(key), dir);
      if (config.present() && Writes(*config.value, section, key))
        dir = AnchorOf(command_line_, config.path.Key(section).Key(key), base_dir_);
      if (set.present())
        for (std::size_t j = 0; j < set.value->size(); ++j)
          if (k.Within(ParseOverride((*set.value)[j].get<std::string>()).target))
            dir = AnchorOf(command_line_, set.path.Index(j), base_dir_);
      out.push_back({k, dir});
    }
    return out;
  }

  json ReadBase(const JsonNode& node) {
    if (node.value->is_string()) {
      const fs::path given(node.value->get<std::string>());
      if (given.empty()) r_.Fail(node.path, "empty path");
      const fs::path file =
          given.is_absolute() ? given : AnchorOf(command_line_, node.path, base_dir_) / given;
      base_file_dir_ = fs::absolute(file).lexically_normal().parent_path();
      std::string text;
      try {
        text = ReadConfigFileText(file.string());
      } catch (const ConfigError& e) {
        r_.Fail(node.path, e.what());
      }
      AddInput("the base config", fs::absolute(file).lexically_normal().string());
      json doc = ParseJsonStrict(text, file.string());
      if (!doc.is_object())
        throw ConfigError(file.string() + ": must be a JSON object (a scenario config)");
      return doc;
    }
    if (!node.value->is_object())
      r_.Fail(node.path, JsonReader::Show(*node.value) +
                             " must be a scenario config file name or a scenario config object");
    return *node.value;
  }

  // Labels become CSV cells and directory names.
  void CheckLabel(const JsonNode& node, const std::string& name) const {
    if (name.empty()) r_.Fail(node.path, "must not be empty");
    for (char c : name)
      if (c == ',' || c == '/' || c == '\\' || c == '"' || c == '\n' || c == '\r')
        r_.Fail(node.path,
                Quoted(name) + " must not contain commas, slashes, quotes or line breaks");
    if (name == "." || name == "..") r_.Fail(node.path, Quoted(name) + " is not a valid name");
  }

  std::vector<VariantDef> DefaultVariants() const {
    std::vector<VariantDef> v;
    for (std::string_view name : kObservers)
      v.push_back({std::string(name), static_cast<ObserverKind>(v.size()), false, json::object()});
    return v;
  }

  std::vector<VariantDef> ReadVariants(const JsonNode& node) {
    r_.ExpectArray(node,
                   "an array of observer names, \"PID\" or {\"name\", \"controller\"} objects");
    if (node.value->empty()) r_.Fail(node.path, "needs at least one variant");
    std::vector<VariantDef> out;
    for (std::size_t i = 0; i < node.value->size(); ++i) {
      const JsonNode v{&(*node.value)[i], node.path.Index(i)};
      VariantDef def;
      if (v.value->is_string() && v.value->get<std::string>() == ControllerVariant::kPidName) {
        // The PID with the scenario's PID gains (PidOptions defaults).
        def.pid = true;
        def.name = ControllerVariant::kPidName;
        def.controller = json::object();
      } else if (v.value->is_string()) {
        def.observer = static_cast<ObserverKind>(r_.Choice(v, kObservers, 0));
        def.name = ObserverName(def.observer);
        def.controller = json::object();
      } else if (v.value->is_object()) {
        r_.CheckKeys(v, kVariantKeys);
        r_.Require(v, "name");
        r_.Require(v, "controller");
        def.name = r_.String(r_.Child(v, "name"), "");
        CheckLabel(r_.Child(v, "name"), def.name);
        const JsonNode c = r_.Child(v, "controller");
        r_.ExpectObject(c, "an object merged over the scenario's controller");
        const JsonNode type = r_.Child(c, "type");
        def.pid = type.present() && type.value->is_string() && *type.value == "pid";
        if (!def.pid) {
          r_.Require(c, "observer");
          def.observer =
              static_cast<ObserverKind>(r_.Choice(r_.Child(c, "observer"), kObservers, 0));
        }
        def.controller = *c.value;
      } else {
        r_.Fail(v.path, JsonReader::Show(*v.value) + " must be an observer name (" +
                            JoinNames(kObservers) +
                            "), \"PID\" or a {\"name\", \"controller\"} object");
      }
      for (const VariantDef& other : out)
        if (other.name == def.name)
          r_.Fail(v.path, "variant " + Quoted(def.name) + " is listed twice");
      out.push_back(std::move(def));
    }
    return out;
  }

  const ScenarioDef& FindScenario(const JsonNode& node, const std::vector<ScenarioDef>& list) {
    const std::string name = r_.String(node, "");
    std::vector<std::string_view> names;
    for (const ScenarioDef& s : list) {
      if (s.name == name) return s;
      names.push_back(s.name);
    }
    std::string msg = Quoted(name) + " is not one of the scenarios (" + JoinNames(names) + ")";
    if (const std::optional<std::string> best = ClosestMatch(name, names))
      msg += "; did you mean " + Quoted(*best) + "?";
    r_.Fail(node.path, msg);
  }

  void ReadHarmonic(const JsonNode& node, std::vector<ScenarioDef>* scenarios, BenchConfig* out) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kHarmonicKeys);
    r_.Require(node, "scenarios");
    r_.Require(node, "variants");
    const std::vector<VariantDef> variants = ReadVariants(r_.Child(node, "variants"));
    const JsonNode names = r_.Child(node, "scenarios");
    r_.ExpectArray(names, "an array of scenario names");
    for (std::size_t i = 0; i < names.value->size(); ++i) {
      const JsonNode n{&(*names.value)[i], names.path.Index(i)};
      const ScenarioDef& found = FindScenario(n, *scenarios);
      ScenarioDef& s = (*scenarios)[&found - scenarios->data()];
      for (const VariantDef& v : variants) {
        const auto same = [&](const VariantDef& w) { return w.name == v.name; };
        if (std::none_of(s.variants.begin(), s.variants.end(), same)) s.variants.push_back(v);
      }
      out->harmonic_scenarios.push_back(s.name);
    }
    for (const VariantDef& v : variants) out->harmonic_variants.push_back(v.name);
  }

  // What the ω0 sweep and the discretization study share: an object with
  // `keys`, one "scenario" by name, the required list `values`, and
  // "variants" of its own or the bench's.
  struct StudyHead {
    const ScenarioDef& scenario;
    std::vector<VariantDef> variants;
  };
  StudyHead ReadStudyHead(const JsonNode& node, std::span<const std::string_view> keys,
                          std::string_view values, const std::vector<ScenarioDef>& scenarios,
                          const std::vector<VariantDef>& defaults) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, keys);
    r_.Require(node, "scenario");
    r_.Require(node, values);
    const ScenarioDef& s = FindScenario(r_.Child(node, "scenario"), scenarios);
    const JsonNode own = r_.Child(node, "variants");
    // The studies vary observer settings (ω0, the form): the PID, which
    // has no observer, is left out of the bench's list and refused in a
    // study's own.
    std::vector<VariantDef> out;
    if (own.present()) {
      out = ReadVariants(own);
      for (std::size_t i = 0; i < out.size(); ++i)
        if (out[i].pid)
          r_.Fail(own.path.Index(i),
                  Quoted(out[i].name) + " is a PID, which has no observer for this study to vary");
    } else {
      for (const VariantDef& v : defaults)
        if (!v.pid) out.push_back(v);
    }
    return {s, std::move(out)};
  }

  void ReadSweep(const JsonNode& node, const std::vector<ScenarioDef>& scenarios,
                 const std::vector<VariantDef>& defaults, BenchConfig* out) {
    const auto [s, variants] = ReadStudyHead(node, kSweepKeys, "omega0", scenarios, defaults);
    const std::vector<double> omega0 = PositiveList(r_.Child(node, "omega0"));
    out->omega0_sweep_scenario = s.name;
    for (const VariantDef& v : variants)
      for (double w : omega0) {
        const std::string what = "omega0_sweep at omega0 = " + JsonReader::ShowNumber(w);
        out->omega0_sweep.push_back({v.name, w, out->runs.size()});
        out->runs.push_back(MakeRun(
            s, v, [w](json& ctl, json&) { ctl["omega0"] = w; }, what));
      }
  }

  void ReadDiscretization(const JsonNode& node, const std::vector<ScenarioDef>& scenarios,
                          const std::vector<VariantDef>& defaults, BenchConfig* out) {
    const auto [s, variants] = ReadStudyHead(node, kDiscretizationKeys, "Ts", scenarios, defaults);
    const std::vector<double> Ts = PositiveList(r_.Child(node, "Ts"));
    std::vector<ObserverForm> forms = {ObserverForm::kCurrent, ObserverForm::kPredictive};
    const JsonNode f = r_.Child(node, "forms");
    if (f.present()) {
      r_.ExpectArray(f, "an array of \"current\" and \"predictive\"");
      if (f.value->empty()) r_.Fail(f.path, "needs at least one form");
      forms.clear();
      for (std::size_t i = 0; i < f.value->size(); ++i)
        forms.push_back(
            static_cast<ObserverForm>(r_.Choice({&(*f.value)[i], f.path.Index(i)}, kForms, 0)));
    }
    out->discretization_scenario = s.name;
    for (ObserverForm form : forms)
      for (double ts : Ts)
        for (const VariantDef& v : variants) {
          const std::string form_name(kForms[static_cast<int>(form)]);
          const std::string what =
              "discretization at " + form_name + ", Ts = " + JsonReader::ShowNumber(ts);
          out->discretization.push_back({form, ts, v.name, out->runs.size()});
          out->runs.push_back(MakeRun(
              s, v,
              [=](json& ctl, json& sim) {
                ctl["observer_form"] = form_name;
                sim["Ts"] = ts;
              },
              what));
        }
  }

  std::vector<double> PositiveList(const JsonNode& node) {
    r_.ExpectArray(node, "an array of numbers > 0");
    if (node.value->empty()) r_.Fail(node.path, "needs at least one value");
    std::vector<double> out;
    for (std::size_t i = 0; i < node.value->size(); ++i)
      out.push_back(r_.Number({&(*node.value)[i], node.path.Index(i)}, 1.0, Bound::kPositive));
    return out;
  }

  // base ⊕ config ⊕ set, then the tuned gains, the variant's controller and
  // a study's own changes, read as a scenario config.
  BenchRun MakeRun(const ScenarioDef& s, const VariantDef& v,
                   const std::function<void(json& controller, json& sim)>& study,
                   const std::string& what) {
    std::string label = source_ + ": scenario " + Quoted(s.name) + ", variant " + Quoted(v.name);
    if (!what.empty()) label += " (" + what + ")";
    json doc = s.document;
    json& ctl = doc["controller"];
    if (!ctl.is_object() && !ctl.is_null())
      throw ConfigError(label + ": controller: " + JsonReader::Show(ctl) + " must be an object");
    if (v.pid) {
      SetControllerType("pid", &ctl);
      if (tuned_) ApplyTunedGains(v, &ctl);
    } else {
      SetControllerType("adrc", &ctl);
      if (tuned_) ApplyTunedGains(v, &ctl);
      ctl["observer"] = ObserverName(v.observer);
    }
    ctl.merge_patch(v.controller);
    if (study) {
      json& sim = doc["sim"];
      if (!sim.is_object()) sim = json::object();
      study(ctl, sim);
    }
    std::vector<PathAnchor> anchors = s.anchors;
    // The variant's controller is written in the bench file.
    if (Writes(json{{"controller", v.controller}}, "controller", "input_csv"))
      anchors.push_back({KeyPath("controller", "input_csv"), base_dir_});
    const LoadedConfig cfg = ReadConfig(doc, label, base_dir_, anchors);
    AddRunInputs(doc, anchors, cfg.resolved);
    const auto type = cfg.scenario.controller.type;
    if (type != (v.pid ? ControllerOptions::Type::kPid : ControllerOptions::Type::kAdrc))
      throw ConfigError(label + ": controller.type: the bench compares the observers' ADRC and " +
                        "the PID; this variant needs \"" + (v.pid ? "pid" : "adrc") + "\"");
    BenchRun run;
    run.scenario = s.name;
    run.variant = v.name;
    run.config = cfg.scenario;
    run.steady_start = cfg.steady_start;
    return run;
  }

  // The variant's tuned ω0, ωc (and ωd for a harmonic observer) into the
  // run's controller.
  void ApplyTunedGains(const VariantDef& v, json* ctl) const {
    const ControllerVariant key =
        v.pid ? ControllerVariant::Pid() : ControllerVariant::Adrc(v.observer);
    const auto it = tuned_->by_variant.find(key);
    // A gains file without a PID (a tune of the observers only) leaves the
    // PID at its configured gains: the baseline stays in the comparison.
    if (it == tuned_->by_variant.end() && v.pid) return;
    if (it == tuned_->by_variant.end()) {
      std::vector<std::string_view> have;
      for (const auto& [kind, g] : tuned_->by_variant) have.push_back(kind.name());
      throw ConfigError(tuned_->source + ": no tuned gains for " + key.name() +
                        " (needed by variant " + Quoted(v.name) + "); the file holds " +
                        JoinNames(have));
    }
    const Gains& g = it->second;
    if (v.pid) {
      // (15.4) from ωc: explicit gains and a tracking time would override it.
      for (const char* k : {"kp", "ki", "kd", "tt"}) ctl->erase(k);
      (*ctl)["omegac"] = g.omegac;
      (*ctl)["omegaf"] = g.omegaf;
      return;
    }
    (*ctl)["omega0"] = g.omega0;
    (*ctl)["omegac"] = g.omegac;
    if (IsHarmonicVariant(v.observer)) (*ctl)["omegad"] = g.omegad;
  }

  // The files a run reads. ReadConfig resolves these paths as FilePath
  // does; the hull file is not part of the resolved config, so it is
  // resolved here the same way.
  void AddRunInputs(const json& doc, std::span<const PathAnchor> anchors, const json& r) {
    const json* hull =
        doc.contains("vessel") && doc["vessel"].is_object() && doc["vessel"].contains("params_file")
            ? &doc["vessel"]["params_file"]
            : nullptr;
    if (hull && hull->is_string()) {
      const fs::path given(hull->get<std::string>());
      const fs::path dir = AnchorOf(anchors, KeyPath("vessel", "params_file"), base_dir_);
      AddInput("vessel.params_file",
               fs::absolute(given.is_absolute() ? given : dir / given).lexically_normal().string());
    }
    if (r.contains("controller") && r["controller"].contains("input_csv"))
      AddInput("controller.input_csv", r["controller"]["input_csv"].get<std::string>());
    if (r.contains("reference") && r["reference"].contains("file"))
      AddInput("reference.file", r["reference"]["file"].get<std::string>());
  }

  void AddInput(const std::string& role, const std::string& path) {
    for (const NamedPath& p : inputs_)
      if (p.path == path) return;
    inputs_.push_back({role, path});
  }

  JsonReader r_;
  std::string source_;
  fs::path base_dir_;
  std::vector<PathAnchor> command_line_;
  fs::path base_file_dir_;  // the base config's folder, when it is a file
  const TunedGains* tuned_;
  std::vector<NamedPath> inputs_;
};

}  // namespace

std::span<const std::string_view> DefaultBenchVariants() { return kObservers; }

BenchConfig LoadBenchConfigText(std::string_view text, const std::string& source,
                                const fs::path& base_dir, std::span<const std::string> overrides,
                                const TunedGains* tuned) {
  std::vector<ConfigOverride> parsed;
  for (const std::string& a : overrides) parsed.push_back(ParseOverride(a));
  json document = ParseJsonStrict(text, source);
  for (const ConfigOverride& o : parsed) ApplyOverride(o, &document);
  return BenchReader(source, base_dir, CommandLineAnchors(parsed), tuned).Read(document);
}

BenchConfig LoadBenchConfigFile(const std::string& path, std::span<const std::string> overrides,
                                const TunedGains* tuned) {
  return LoadBenchConfigText(ReadConfigFileText(path), path, fs::path(path).parent_path(),
                             overrides, tuned);
}

}  // namespace usvtune
