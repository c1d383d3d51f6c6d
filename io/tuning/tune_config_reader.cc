#include "io/tuning/tune_config_reader.h"

#include <array>
#include <optional>
#include <sstream>

#include "io/closest_match.h"
#include "io/config_overrides.h"
#include "io/integer_limits.h"
#include "io/json_reader.h"
#include "io/verification/verify_config_reader.h"
#include "optimizers/tuning/nlopt_algorithms.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::array<std::string_view, 19> kTuneKeys = {"variants",
                                                        "criterion",
                                                        "weights",
                                                        "Q",
                                                        "R",
                                                        "penalty",
                                                        "min_bandwidth_ratio",
                                                        "per_channel",
                                                        "bounds",
                                                        "global",
                                                        "local",
                                                        "seed",
                                                        "max_time",
                                                        "aggregate",
                                                        "cvar_alpha",
                                                        "threads",
                                                        "scenarios",
                                                        "uncertainty",
                                                        "constraints"};
constexpr std::array<std::string_view, 2> kConstraintKeys = {"min_phase_margin_deg",
                                                             "min_gain_margin_db"};
constexpr std::array<std::string_view, 3> kWeightKeys = {"error", "effort", "rate"};
constexpr std::array<std::string_view, 4> kBoundKeys = {"omega0", "omegac", "omegad", "omegaf"};
constexpr std::array<std::string_view, 3> kGlobalKeys = {"algorithm", "evaluations",
                                                         "local_algorithm"};
constexpr std::array<std::string_view, 3> kLocalKeys = {"algorithm", "evaluations", "xtol_rel"};
constexpr std::array<std::string_view, 2> kScenarioKeys = {"name", "set"};
// Same order as ErrorCriterion, Aggregate, ObserverKind.
constexpr std::array<std::string_view, 3> kCriteria = {"ISE", "IAE", "ITAE"};
constexpr std::array<std::string_view, 3> kAggregates = {"mean", "max", "cvar"};
// The six observers in ObserverKind order, then the PID baseline.
constexpr std::array<std::string_view, 7> kVariants = {"LESO",  "GESO",  "HESO", "NLESO",
                                                       "NGESO", "NHESO", "PID"};

ControllerVariant VariantAt(std::size_t i) {
  return i == 6 ? ControllerVariant::Pid() : ControllerVariant::Adrc(static_cast<ObserverKind>(i));
}

std::vector<std::string_view> Names(std::span<const NamedAlgorithm> list) {
  std::vector<std::string_view> v;
  for (const NamedAlgorithm& a : list) v.push_back(a.name);
  return v;
}

json Vec(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

// The largest cost weight (w_e, w_u, w_du, Q_i, R_i). J sums K weighted
// squares (equations.md §11), so a weight near DBL_MAX overflows on the first
// nonzero sample and a stable run reads as "non-finite" at t = 0. With
// each weight <= 1e12, the product w_e Q_i stays below 1e24 and J
// overflows only when the unweighted sums pass ~1e284, which no run kept
// within sim.error_bound reaches; 1e12 is still 1e12 times any weight a
// tuning needs to make one term dominate.
constexpr double kMaxCostWeight = 1e12;
// The largest penalty P: the costliest outcome is 4P (a refused scenario),
// which must stay finite; 1e30 leaves room for that and lies far above the
// cost of any stable run at weights <= kMaxCostWeight.
constexpr double kMaxPenalty = 1e30;
// Integer bounds (docs/config_reference.md).
constexpr long long kMaxEvaluations = 100000000;

// The index of `kind` in `list`, if there: a variant tuned twice would only
// cost time and make the results ambiguous.
std::optional<std::size_t> FindDuplicate(const std::vector<ControllerVariant>& list,
                                         ControllerVariant kind) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i] == kind) return i;
  return std::nullopt;
}

class TuneReader {
 public:
  explicit TuneReader(const std::string& source) : r_(source) {}

  void Read(const JsonNode& node, TuneConfig* out) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kTuneKeys);
    ReadVariants(r_.Child(node, "variants"), out);
    ReadCost(node, &out->cost);
    ReadGainSpace(node, &out->gains);
    ReadConstraints(r_.Child(node, "constraints"), &out->constraints);
    ReadTuner(node, &out->tuner);
    ReadRobust(node, &out->robust);
    out->resolved_tune = Resolved(*out);
  }

  // The scenario list: name and `set` assignments.
  std::vector<std::pair<std::string, std::vector<std::string>>> ReadScenarioList(
      const JsonNode& node) {
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    r_.ExpectArray(node, "an array of {\"name\", \"set\"} objects");
    if (!node.present()) return out;
    for (std::size_t i = 0; i < node.value->size(); ++i) {
      const JsonNode s{&(*node.value)[i], node.path.Index(i)};
      if (!s.value->is_object()) r_.Fail(s.path, JsonReader::Show(*s.value) + " must be an object");
      r_.CheckKeys(s, kScenarioKeys);
      std::string name = r_.String(r_.Child(s, "name"), "scenario " + std::to_string(i));
      const JsonNode set = r_.Child(s, "set");
      r_.ExpectArray(set, "an array of \"path=value\" strings");
      std::vector<std::string> sets;
      if (set.present())
        for (std::size_t j = 0; j < set.value->size(); ++j)
          sets.push_back(r_.String(JsonNode{&(*set.value)[j], set.path.Index(j)}, ""));
      out.emplace_back(std::move(name), std::move(sets));
    }
    return out;
  }

  const JsonReader& reader() const { return r_; }

 private:
  // J's criterion, weights and penalty (equations.md §11).
  void ReadCost(const JsonNode& node, CostOptions* out) const {
    CostOptions& c = *out;
    c.criterion = static_cast<ErrorCriterion>(
        r_.Choice(r_.Child(node, "criterion"), kCriteria, static_cast<int>(c.criterion)));
    const JsonNode w = r_.Child(node, "weights");
    r_.ExpectObject(w);
    r_.CheckKeys(w, kWeightKeys);
    c.w_error = Weight(r_.Child(w, "error"), c.w_error);
    c.w_effort = Weight(r_.Child(w, "effort"), c.w_effort);
    c.w_rate = Weight(r_.Child(w, "rate"), c.w_rate);
    c.Q = Weights(r_.Child(node, "Q"), c.Q);
    c.R = Weights(r_.Child(node, "R"), c.R);
    const JsonNode penalty = r_.Child(node, "penalty");
    c.penalty = r_.Number(penalty, c.penalty, Bound::kPositive);
    CheckAtMost(penalty.path, c.penalty, kMaxPenalty,
                "1e30 (4 P, the largest cost, must be finite)");
    c.min_bandwidth_ratio = r_.Number(r_.Child(node, "min_bandwidth_ratio"), c.min_bandwidth_ratio,
                                      Bound::kNonNegative);
  }

  void ReadGainSpace(const JsonNode& node, GainSpaceOptions* out) {
    GainSpaceOptions& g = *out;
    g.per_channel = r_.Bool(r_.Child(node, "per_channel"), g.per_channel);
    const JsonNode b = r_.Child(node, "bounds");
    r_.ExpectObject(b);
    r_.CheckKeys(b, kBoundKeys);
    g.omega0 = ReadBounds(r_.Child(b, "omega0"), g.omega0);
    g.omegac = ReadBounds(r_.Child(b, "omegac"), g.omegac);
    g.omegad = ReadBounds(r_.Child(b, "omegad"), g.omegad);
    g.omegaf = ReadBounds(r_.Child(b, "omegaf"), g.omegaf);
  }

  // The loop-margin constraints (equations.md §16.4).
  void ReadConstraints(const JsonNode& node, MarginConstraints* out) const {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kConstraintKeys);
    const JsonNode pm = r_.Child(node, "min_phase_margin_deg");
    out->min_phase_margin_deg = r_.Number(pm, out->min_phase_margin_deg, Bound::kNonNegative);
    if (!(out->min_phase_margin_deg < 180.0))
      r_.Fail(pm.path, JsonReader::ShowNumber(out->min_phase_margin_deg) +
                           " must be < 180 (a phase margin is at most 180 degrees)");
    out->min_gain_margin_db = r_.Number(r_.Child(node, "min_gain_margin_db"),
                                        out->min_gain_margin_db, Bound::kNonNegative);
  }

  // The global and local NLopt stages, the seed and the time budget.
  void ReadTuner(const JsonNode& node, TunerOptions* out) {
    TunerOptions& t = *out;
    const JsonNode gl = r_.Child(node, "global");
    r_.ExpectObject(gl);
    r_.CheckKeys(gl, kGlobalKeys);
    static const std::vector<std::string_view> global = Names(GlobalAlgorithms());
    static const std::vector<std::string_view> local = Names(LocalAlgorithms());
    t.global_algorithm = Algorithm(r_.Child(gl, "algorithm"), global, t.global_algorithm);
    t.global_evaluations = static_cast<int>(
        r_.Integer(r_.Child(gl, "evaluations"), t.global_evaluations, 0, kMaxEvaluations));
    t.mlsl_local_algorithm =
        Algorithm(r_.Child(gl, "local_algorithm"), local, t.mlsl_local_algorithm);
    const JsonNode lo = r_.Child(node, "local");
    r_.ExpectObject(lo);
    r_.CheckKeys(lo, kLocalKeys);
    t.local_algorithm = Algorithm(r_.Child(lo, "algorithm"), local, t.local_algorithm);
    t.local_evaluations = static_cast<int>(
        r_.Integer(r_.Child(lo, "evaluations"), t.local_evaluations, 0, kMaxEvaluations));
    t.local_xtol_rel = r_.Number(r_.Child(lo, "xtol_rel"), t.local_xtol_rel, Bound::kPositive);
    t.seed = r_.Seed(r_.Child(node, "seed"), t.seed);
    t.max_time_s = r_.Number(r_.Child(node, "max_time"), t.max_time_s, Bound::kNonNegative);
  }

  // How the scenarios' costs combine, and the threads that run them.
  void ReadRobust(const JsonNode& node, RobustCostOptions* out) {
    RobustCostOptions& ro = *out;
    ro.aggregate = static_cast<Aggregate>(
        r_.Choice(r_.Child(node, "aggregate"), kAggregates, static_cast<int>(ro.aggregate)));
    const JsonNode alpha = r_.Child(node, "cvar_alpha");
    ro.cvar_alpha = r_.Number(alpha, ro.cvar_alpha, Bound::kNonNegative);
    if (!(ro.cvar_alpha < 1.0))
      r_.Fail(alpha.path, JsonReader::ShowNumber(ro.cvar_alpha) + " must be < 1");
    ro.threads =
        static_cast<int>(r_.Integer(r_.Child(node, "threads"), ro.threads, 0, kMaxThreads));
  }

  // The "tune" section with every default filled in (without "scenarios",
  // which LoadTuneConfigText adds).
  static json Resolved(const TuneConfig& config) {
    const CostOptions& c = config.cost;
    const GainSpaceOptions& g = config.gains;
    const TunerOptions& t = config.tuner;
    const RobustCostOptions& ro = config.robust;
    return {{"variants", VariantNames(config.variants)},
            {"criterion", ErrorCriterionName(c.criterion)},
            {"weights", {{"error", c.w_error}, {"effort", c.w_effort}, {"rate", c.w_rate}}},
            {"Q", Vec(c.Q)},
            {"R", Vec(c.R)},
            {"penalty", c.penalty},
            {"min_bandwidth_ratio", c.min_bandwidth_ratio},
            {"per_channel", g.per_channel},
            {"bounds",
             {{"omega0", {g.omega0.lo, g.omega0.hi}},
              {"omegac", {g.omegac.lo, g.omegac.hi}},
              {"omegad", {g.omegad.lo, g.omegad.hi}},
              {"omegaf", {g.omegaf.lo, g.omegaf.hi}}}},
            {"constraints",
             {{"min_phase_margin_deg", config.constraints.min_phase_margin_deg},
              {"min_gain_margin_db", config.constraints.min_gain_margin_db}}},
            {"global",
             {{"algorithm", t.global_algorithm},
              {"evaluations", t.global_evaluations},
              {"local_algorithm", t.mlsl_local_algorithm}}},
            {"local",
             {{"algorithm", t.local_algorithm},
              {"evaluations", t.local_evaluations},
              {"xtol_rel", t.local_xtol_rel}}},
            {"seed", t.seed},
            {"max_time", t.max_time_s},
            {"aggregate", AggregateName(ro.aggregate)},
            {"cvar_alpha", ro.cvar_alpha},
            {"threads", ro.threads}};
  }

  void CheckAtMost(const JsonPath& path, double x, double max, const std::string& why) const {
    if (x > max) r_.Fail(path, JsonReader::ShowNumber(x) + " must be <= " + why);
  }
  static constexpr const char* kWeightRule = "1e12 (a larger weight overflows the cost)";
  double Weight(const JsonNode& node, double fallback) const {
    const double x = r_.Number(node, fallback, Bound::kNonNegative);
    CheckAtMost(node.path, x, kMaxCostWeight, kWeightRule);
    return x;
  }
  // A number for all three channels, or an array of three.
  Eigen::Vector3d Weights(const JsonNode& node, const Eigen::Vector3d& fallback) const {
    const Eigen::Vector3d v = r_.Vector3(node, fallback, Bound::kNonNegative, true);
    const bool array = node.present() && node.value->is_array();
    for (int i = 0; i < 3; ++i)
      CheckAtMost(array ? node.path.Index(i) : node.path, v[i], kMaxCostWeight, kWeightRule);
    return v;
  }

  GainBounds ReadBounds(const JsonNode& node, GainBounds fallback) {
    const Eigen::VectorXd v =
        r_.Numbers(node, Eigen::Vector2d(fallback.lo, fallback.hi), 2, Bound::kPositive);
    if (!(v[0] < v[1]))
      r_.Fail(node.path, "[" + JsonReader::ShowNumber(v[0]) + ", " + JsonReader::ShowNumber(v[1]) +
                             "]: lower bound must be < upper bound");
    return {v[0], v[1]};
  }

  std::string Algorithm(const JsonNode& node, const std::vector<std::string_view>& valid,
                        const std::string& fallback) {
    // Choice names the valid algorithms and the closest one.
    int def = 0;
    for (std::size_t i = 0; i < valid.size(); ++i)
      if (valid[i] == fallback) def = static_cast<int>(i);
    return std::string(valid[r_.Choice(node, valid, def)]);
  }

  void ReadVariants(const JsonNode& node, TuneConfig* out) {
    r_.ExpectArray(node, "an array of variant names (the six observers, PID)");
    if (!node.present()) return;
    out->variants.clear();
    for (std::size_t i = 0; i < node.value->size(); ++i) {
      const JsonNode element{&(*node.value)[i], node.path.Index(i)};
      const ControllerVariant kind = VariantAt(r_.Choice(element, kVariants, 0));
      if (const auto dup = FindDuplicate(out->variants, kind))
        r_.Fail(element.path, "\"" + std::string(kind.name()) + "\" is listed twice (also [" +
                                  std::to_string(*dup) + "])");
      out->variants.push_back(kind);
    }
    if (out->variants.empty()) r_.Fail(node.path, "[] must name at least one variant");
  }

  static json VariantNames(const std::vector<ControllerVariant>& v) {
    json a = json::array();
    for (ControllerVariant k : v) a.push_back(k.name());
    return a;
  }

  JsonReader r_;
};

}  // namespace

std::vector<ControllerVariant> ParseVariantList(const std::string& list) {
  std::vector<ControllerVariant> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    bool found = false;
    for (std::size_t i = 0; i < kVariants.size(); ++i)
      if (kVariants[i] == item) {
        const ControllerVariant kind = VariantAt(i);
        if (FindDuplicate(out, kind))
          throw ConfigError("--variants: \"" + item + "\" is listed twice in \"" + list + "\"");
        out.push_back(kind);
        found = true;
      }
    if (!found) {
      std::string msg = "--variants: \"" + item + "\" is not one of " + JoinNames(kVariants);
      if (const auto best = ClosestMatch(item, kVariants))
        msg += "; did you mean \"" + *best + "\"?";
      throw ConfigError(msg);
    }
  }
  if (out.empty()) throw ConfigError("--variants: names no variant");
  return out;
}

namespace {

// tune.uncertainty: the robust set is N draws of the base
// (analysis/uncertainty.h) instead of a hand-listed one. Returns the
// section resolved; the hull file, if any, goes to `inputs`.
json AddDrawnScenarios(const JsonReader& r, const JsonNode& node, const fs::path& base_dir,
                       TuneConfig* out, std::vector<NamedPath>* inputs) {
  UncertaintySection u = ReadUncertaintySection(r, node, base_dir);
  std::vector<Scenario> draws;
  try {
    draws = DrawScenarios(out->base.scenario, u.spec, nullptr);
  } catch (const std::invalid_argument& e) {
    r.Fail(node.path, e.what());
  }
  for (std::size_t i = 0; i < draws.size(); ++i) {
    LoadedConfig c = out->base;
    c.scenario = draws[i];
    c.resolved = DrawnScenarioConfig(out->base, draws[i]);
    out->scenario_names.push_back("draw_" + std::to_string(i));
    out->scenarios.push_back(std::move(c));
  }
  *inputs = u.input_files;
  return u.resolved;
}

}  // namespace

TuneConfig LoadTuneConfigText(std::string_view text, const std::string& source,
                              const fs::path& base_dir, std::span<const std::string> overrides) {
  std::vector<ConfigOverride> parsed;
  for (const std::string& a : overrides) parsed.push_back(ParseOverride(a));
  json document = ParseJsonStrict(text, source);
  for (const ConfigOverride& o : parsed) ApplyOverride(o, &document);

  TuneConfig out;
  // Default: the six observers (the PID is tuned when listed).
  for (std::size_t i = 0; i < 6; ++i) out.variants.push_back(VariantAt(i));
  const std::vector<PathAnchor> cli = CommandLineAnchors(parsed);
  out.base = ReadConfig(document, source, base_dir, cli);
  // The controller holds the start gains: the ADRC ones for the
  // observers, the PID's for the PID (equations.md §12.3).
  if (out.base.scenario.controller.type == ControllerOptions::Type::kOpenLoop)
    throw ConfigError(source + ": controller.type: tuning needs an \"adrc\" or \"pid\" controller");
  TuneReader reader(source);
  const JsonNode root = reader.reader().Root(document);
  const JsonNode tune = reader.reader().Child(root, "tune");
  reader.Read(tune, &out);
  const auto list = reader.ReadScenarioList(reader.reader().Child(tune, "scenarios"));
  json names = json::array();
  const JsonNode drawn = reader.reader().Child(tune, "uncertainty");
  std::vector<NamedPath> drawn_inputs;
  if (drawn.present()) {
    if (!list.empty())
      reader.reader().Fail(drawn.path, "give tune.scenarios or tune.uncertainty, not both");
    out.resolved_tune["uncertainty"] =
        AddDrawnScenarios(reader.reader(), drawn, base_dir, &out, &drawn_inputs);
  } else if (list.empty()) {
    out.scenario_names = {"base"};
    out.scenarios = {out.base};
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    json doc = document;
    // A file name in a scenario's `set` is relative to where the `set`
    // entry was written: the config file, or the command line when a
    // --set supplied the entry itself.
    std::vector<PathAnchor> anchors = cli;
    for (std::size_t j = 0; j < list[i].second.size(); ++j) {
      const ConfigOverride o = ParseOverride(list[i].second[j]);
      ApplyOverride(o, &doc);
      const JsonPath entry = JsonPath().Key("tune").Key("scenarios").Index(i).Key("set").Index(j);
      fs::path dir = base_dir;
      for (const PathAnchor& a : cli)
        if (entry.Within(a.path)) dir = a.dir;
      anchors.push_back({o.target, dir});
    }
    // Named in messages by the scenario, so that a bad `set` is found.
    LoadedConfig c = ReadConfig(
        doc, source + " (tune.scenarios[" + std::to_string(i) + "] \"" + list[i].first + "\")",
        base_dir, anchors);
    if (c.scenario.controller.type == ControllerOptions::Type::kOpenLoop)
      throw ConfigError(source + ": tune.scenarios[" + std::to_string(i) +
                        "]: tuning needs an \"adrc\" or \"pid\" controller");
    out.scenario_names.push_back(list[i].first);
    out.scenarios.push_back(std::move(c));
    names.push_back({{"name", list[i].first}, {"set", list[i].second}});
  }
  out.resolved_tune["scenarios"] = names;
  out.input_files = out.base.input_files;
  out.input_files.insert(out.input_files.end(), drawn_inputs.begin(), drawn_inputs.end());
  for (const LoadedConfig& c : out.scenarios)
    out.input_files.insert(out.input_files.end(), c.input_files.begin(), c.input_files.end());
  return out;
}

TuneConfig LoadTuneConfigFile(const std::string& path, std::span<const std::string> overrides) {
  TuneConfig c =
      LoadTuneConfigText(ReadConfigFileText(path), path, fs::path(path).parent_path(), overrides);
  c.input_files.insert(c.input_files.begin(), {"the config file", path});
  return c;
}

TuneVariantsOptions TuneSearchOptions(const TuneConfig& config, double max_time_s) {
  TuneVariantsOptions o;
  o.variants = config.variants;
  o.cost = config.cost;
  o.robust = config.robust;
  o.gains = config.gains;
  o.constraints = config.constraints;
  o.margin_scenario = config.base.scenario;
  o.tuner = config.tuner;
  o.max_time_s = max_time_s >= 0.0 ? max_time_s : config.tuner.max_time_s;
  o.steady_start_s = config.scenarios.front().steady_start;
  return o;
}

}  // namespace usvtune
