#include "io/config_reader.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "io/closest_match.h"
#include "io/config_overrides.h"
#include "io/csv_table.h"
#include "io/hull_params_file.h"
#include "io/integer_limits.h"
#include "io/json_reader.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Keys = std::span<const std::string_view>;

json ToJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
json ToJson(const std::array<double, 3>& v) {
  return json(std::vector<double>(v.begin(), v.end()));
}

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

bool Contains(Keys keys, std::string_view key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// ---- key sets, in the order docs/config_reference.md lists them ----------

// "tune" is read by io/tuning/tune_config_reader.h and "uncertainty" by
// io/verification/verify_config_reader.h (strictly); a scenario reader lets
// them through so that a tune or verify config also simulates as is.
constexpr std::array<std::string_view, 8> kTopKeys = {
    "vessel", "disturbance", "noise", "reference", "controller", "sim", "tune", "uncertainty"};
constexpr std::array<std::string_view, 4> kVesselKeys = {"preset", "params", "plant_scale",
                                                         "params_file"};
constexpr std::array<std::string_view, 2> kPresets = {"paper", "cybership2"};

constexpr std::array<std::string_view, 5> kDisturbanceTypes = {"bias", "sinusoid", "polynomial",
                                                               "wind", "waves"};
constexpr std::array<std::string_view, 2> kBiasKeys = {"type", "value"};
constexpr std::array<std::string_view, 4> kSinusoidKeys = {"type", "amplitude", "omega", "phase"};
constexpr std::array<std::string_view, 4> kPolynomialKeys = {"type", "d0", "d1", "d2"};
constexpr std::array<std::string_view, 10> kWindKeys = {
    "type", "speed", "direction", "rho",          "cx",
    "cy",   "cn",    "length",    "frontal_area", "lateral_area"};
constexpr std::array<std::string_view, 8> kWavesKeys = {"type",      "hs",   "tp",         "gamma",
                                                        "direction", "gain", "components", "seed"};
const std::array<Keys, 5> kDisturbanceKeys = {
    Keys(kBiasKeys), Keys(kSinusoidKeys), Keys(kPolynomialKeys), Keys(kWindKeys), Keys(kWavesKeys)};

constexpr std::array<std::string_view, 2> kNoiseKeys = {"std", "seed"};

constexpr std::array<std::string_view, 4> kReferenceTypes = {"paper", "circle", "line", "csv"};
constexpr std::array<std::string_view, 1> kPaperRefKeys = {"type"};
constexpr std::array<std::string_view, 7> kCircleKeys = {"type", "radius", "speed",    "x0",
                                                         "y0",   "psi0",   "clockwise"};
constexpr std::array<std::string_view, 5> kLineKeys = {"type", "x0", "y0", "psi0", "speed"};
constexpr std::array<std::string_view, 2> kCsvRefKeys = {"type", "file"};
const std::array<Keys, 4> kReferenceKeys = {Keys(kPaperRefKeys), Keys(kCircleKeys), Keys(kLineKeys),
                                            Keys(kCsvRefKeys)};

// Same order as ControllerOptions::Type.
constexpr std::array<std::string_view, 3> kControllerTypes = {"adrc", "open_loop", "pid"};
constexpr std::array<std::string_view, 12> kAdrcKeys = {
    "type",          "observer", "geso_order",  "omega0",  "omegac",       "omegad",
    "observer_form", "mapping",  "feedforward", "tau_max", "tau_rate_max", "b0"};
constexpr std::array<std::string_view, 3> kOpenLoopKeys = {"type", "input_csv", "excitation"};
constexpr std::array<std::string_view, 11> kPidKeys = {
    "type", "omegac",  "omegaf",      "tt",      "kp",          "ki",
    "kd",   "mapping", "feedforward", "tau_max", "tau_rate_max"};
// Same order as ObserverKind, ObserverForm, InputMapping, ExcitationOptions::Type.
constexpr std::array<std::string_view, 6> kObservers = {"LESO",  "GESO",  "HESO",
                                                        "NLESO", "NGESO", "NHESO"};
constexpr std::array<std::string_view, 2> kForms = {"current", "predictive"};
constexpr std::array<std::string_view, 2> kMappings = {"rotated", "diagonal"};
constexpr std::array<std::string_view, 7> kExcitationKeys = {
    "type", "offset", "amplitude", "omega_min", "omega_max", "components", "seed"};
constexpr std::array<std::string_view, 2> kExcitationTypes = {"multisine", "chirp"};

// Upper bounds of the integer keys (docs/config_reference.md), beside the
// shared ones of io/integer_limits.h: the work they buy (sinusoids per
// sample, observer states) stays bounded.
constexpr long long kMaxGesoOrder = 64;  // the state limit below is the real bound
constexpr long long kMaxComponents = 100000;

constexpr std::array<std::string_view, 7> kSimKeys = {
    "T", "Ts", "substeps", "error_bound", "velocity_bound", "initial_state", "steady_start"};

// `t`, the table's "t" column, is the time base of both the open-loop
// input_csv and the csv reference. The rule is the core's
// (FirstNonIncreasing); the reader only knows the file line to name.
void CheckStrictlyIncreasing(const CsvTable& table, const std::vector<double>& t) {
  if (const std::optional<std::size_t> i = FirstNonIncreasing(t))
    throw CsvError(table.source() + ":" + std::to_string(table.line(*i)) +
                   ": t = " + JsonReader::ShowNumber(t[*i]) +
                   " is not greater than the previous t = " + JsonReader::ShowNumber(t[*i - 1]) +
                   " (t must be strictly increasing)");
}

// A key that belongs to another variant of the same object (another
// disturbance type, reference type or controller type) deserves a better
// message than "unknown key".
std::function<std::optional<std::string>(std::string_view)> MisplacedKey(
    std::span<const Keys> variants, std::span<const std::string_view> variant_names, int chosen,
    std::string what) {
  return [=](std::string_view key) -> std::optional<std::string> {
    for (std::size_t v = 0; v < variants.size(); ++v)
      if (static_cast<int>(v) != chosen && Contains(variants[v], key))
        return "not used by " + what + " of type " + Quoted(variant_names[chosen]) +
               " (it takes: " + JoinNames(variants[chosen]) + ")";
    return std::nullopt;
  };
}

// Reads the keys of one object (a disturbance) and records each value,
// given or default, in the object's resolved form.
struct ResolvingReader {
  const JsonReader& r;
  const JsonNode& node;
  json& resolved;

  Eigen::Vector3d Vector3(std::string_view key, const Eigen::Vector3d& fallback, Bound bound,
                          bool scalar_ok) const {
    const Eigen::Vector3d x = r.Vector3(r.Child(node, key), fallback, bound, scalar_ok);
    resolved[std::string(key)] = ToJson(x);
    return x;
  }
  double Number(std::string_view key, double fallback, Bound bound) const {
    const double x = r.Number(r.Child(node, key), fallback, bound);
    resolved[std::string(key)] = x;
    return x;
  }
};

BiasDisturbance ReadBias(const ResolvingReader& f) {
  f.r.Require(f.node, "value");
  return BiasDisturbance{f.Vector3("value", Eigen::Vector3d::Zero(), Bound::kAny, false)};
}

SinusoidDisturbance ReadSinusoid(const ResolvingReader& f) {
  f.r.Require(f.node, "amplitude");
  SinusoidDisturbance s;
  s.amplitude = f.Vector3("amplitude", Eigen::Vector3d::Zero(), Bound::kAny, false);
  s.omega = f.Vector3("omega", s.omega, Bound::kPositive, true);
  s.phase = f.Vector3("phase", s.phase, Bound::kAny, true);
  return s;
}

PolynomialDisturbance ReadPolynomial(const ResolvingReader& f) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  PolynomialDisturbance p;
  p.d0 = f.Vector3("d0", zero, Bound::kAny, false);
  p.d1 = f.Vector3("d1", zero, Bound::kAny, false);
  p.d2 = f.Vector3("d2", zero, Bound::kAny, false);
  return p;
}

WindOptions ReadWind(const ResolvingReader& f) {
  WindOptions w;
  w.speed_m_s = f.Number("speed", w.speed_m_s, Bound::kNonNegative);
  w.direction_rad = f.Number("direction", w.direction_rad, Bound::kAny);
  w.rho_air = f.Number("rho", w.rho_air, Bound::kPositive);
  w.cx = f.Number("cx", w.cx, Bound::kNonNegative);
  w.cy = f.Number("cy", w.cy, Bound::kNonNegative);
  w.cn = f.Number("cn", w.cn, Bound::kNonNegative);
  w.length_m = f.Number("length", w.length_m, Bound::kPositive);
  w.frontal_area_m2 = f.Number("frontal_area", w.frontal_area_m2, Bound::kPositive);
  w.lateral_area_m2 = f.Number("lateral_area", w.lateral_area_m2, Bound::kPositive);
  return w;
}

WaveOptions ReadWaves(const ResolvingReader& f) {
  WaveOptions w;
  w.hs_m = f.Number("hs", w.hs_m, Bound::kNonNegative);
  w.tp_s = f.Number("tp", w.tp_s, Bound::kPositive);
  w.gamma = f.Number("gamma", w.gamma, Bound::kPositive);
  // γ < 1 would carve a dip at the peak: not a JONSWAP spectrum.
  if (w.gamma < 1.0)
    f.r.Fail(f.node.path.Key("gamma"), JsonReader::Show(f.resolved["gamma"]) + " must be >= 1");
  w.direction_rad = f.Number("direction", w.direction_rad, Bound::kAny);
  w.gain = f.Vector3("gain", w.gain, Bound::kAny, false);
  w.components = static_cast<int>(
      f.r.Integer(f.r.Child(f.node, "components"), w.components, 1, kMaxComponents));
  f.resolved["components"] = w.components;
  w.seed = f.r.Seed(f.r.Child(f.node, "seed"), w.seed);
  f.resolved["seed"] = w.seed;
  return w;
}

class ConfigReader {
 public:
  ConfigReader(std::string source, fs::path base_dir, std::span<const PathAnchor> anchors)
      : r_(std::move(source)), base_dir_(std::move(base_dir)), anchors_(anchors) {}

  LoadedConfig Read(const json& document) {
    const JsonNode root = r_.Root(document);
    r_.CheckKeys(root, kTopKeys);
    ReadVessel(r_.Child(root, "vessel"));
    ReadDisturbances(r_.Child(root, "disturbance"));
    ReadNoise(r_.Child(root, "noise"));
    ReadReference(r_.Child(root, "reference"));
    ReadController(r_.Child(root, "controller"));
    ReadSim(r_.Child(root, "sim"));
    // The cross-field rules live in the core (e.g. T a whole number of Ts);
    // its messages already start with the path.
    std::string why;
    if (!out_.scenario.IsValid(&why)) throw ConfigError(r_.source() + ": " + why);
    return std::move(out_);
  }

 private:
  void ReadVessel(const JsonNode& node) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kVesselKeys);
    const int preset = r_.Choice(r_.Child(node, "preset"), kPresets, 0);
    HullParams nominal = *HullPreset(kPresets[preset]);
    // A hull.json from `usvtune identify`: its "params" replace the preset's
    // coefficients, and explicit `params` keys override them in turn.
    const JsonNode params_file = r_.Child(node, "params_file");
    if (params_file.present()) ReadHullFile(params_file, &nominal);
    const JsonNode params = r_.Child(node, "params");
    r_.ExpectObject(params, "an object of hull coefficients (m11, …, Nrr)");
    r_.CheckKeys(params, HullParams::kNames);
    for (int i = 0; i < HullParams::kSize; ++i)
      nominal[i] = r_.Number(r_.Child(params, HullParams::kNames[i]), nominal[i], Bound::kPositive);
    const std::array<double, HullParams::kSize> factor =
        ReadPlantScale(r_.Child(node, "plant_scale"));
    HullParams plant = nominal;
    for (int i = 0; i < HullParams::kSize; ++i) plant[i] = nominal[i] * factor[i];

    out_.scenario.nominal = nominal;
    out_.scenario.plant = plant;
    json& v = out_.resolved["vessel"];
    v["preset"] = kPresets[preset];
    for (int i = 0; i < HullParams::kSize; ++i) {
      const std::string name(HullParams::kNames[i]);
      v["params"][name] = nominal[i];
      v["plant_scale"][name] = factor[i];
    }
  }

  // The "params" of a hull.json over `nominal`; a problem in that file is
  // reported at vessel.params_file.
  void ReadHullFile(const JsonNode& params_file, HullParams* nominal) {
    const fs::path file = FilePath(params_file);
    try {
      out_.input_files.push_back({"the vessel.params_file", file.string()});
      *nominal = ReadHullParamsFile(file.string(), nominal);
    } catch (const ConfigError& e) {
      r_.Fail(params_file.path, e.what());
    }
  }

  // The plant is the nominal vessel with its true parameters scaled
  // (equations.md §2.6, model uncertainty); a single number scales the masses, as
  // the paper's "m = m + 0.2 m" does.
  std::array<double, HullParams::kSize> ReadPlantScale(const JsonNode& scale) const {
    std::array<double, HullParams::kSize> factor;
    factor.fill(1.0);
    if (scale.present() && scale.value->is_number()) {
      const double s = r_.Number(scale, 1.0, Bound::kPositive);
      factor[0] = factor[1] = factor[2] = s;
    } else if (scale.present()) {
      r_.ExpectObject(
          scale, "a number > 0 (scaling m11, m22, m33) or an object of per-coefficient factors");
      r_.CheckKeys(scale, HullParams::kNames);
      for (int i = 0; i < HullParams::kSize; ++i)
        factor[i] = r_.Number(r_.Child(scale, HullParams::kNames[i]), 1.0, Bound::kPositive);
    }
    return factor;
  }

  void ReadDisturbances(const JsonNode& node) {
    r_.ExpectArray(node, "an array of disturbance objects");
    json& list = out_.resolved["disturbance"] = json::array();
    if (!node.present()) return;
    for (std::size_t i = 0; i < node.value->size(); ++i)
      list.push_back(ReadDisturbance({&(*node.value)[i], node.path.Index(i)}));
  }

  // One disturbance object, added to the scenario; returns it resolved.
  json ReadDisturbance(const JsonNode& d) {
    if (!d.value->is_object()) r_.Fail(d.path, JsonReader::Show(*d.value) + " must be an object");
    r_.Require(d, "type");
    const int type = r_.Choice(r_.Child(d, "type"), kDisturbanceTypes, 0);
    r_.CheckKeys(d, kDisturbanceKeys[type],
                 MisplacedKey(kDisturbanceKeys, kDisturbanceTypes, type, "a disturbance"));
    json resolved = {{"type", kDisturbanceTypes[type]}};
    const ResolvingReader f{r_, d, resolved};
    std::vector<DisturbanceTerm>& list = out_.scenario.disturbances;
    switch (type) {
      case 0:
        list.push_back(ReadBias(f));
        break;
      case 1:
        list.push_back(ReadSinusoid(f));
        break;
      case 2:
        list.push_back(ReadPolynomial(f));
        break;
      case 3:
        list.push_back(ReadWind(f));
        break;
      case 4:
        list.push_back(ReadWaves(f));
        break;
    }
    return resolved;
  }

  void ReadNoise(const JsonNode& node) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kNoiseKeys);
    NoiseOptions& n = out_.scenario.noise;
    n.std = r_.Vector3(r_.Child(node, "std"), n.std, Bound::kNonNegative, true);
    n.seed = r_.Seed(r_.Child(node, "seed"), n.seed);
    out_.resolved["noise"] = {{"std", ToJson(n.std)}, {"seed", n.seed}};
  }

  void ReadReference(const JsonNode& node) {
    r_.ExpectObject(node);
    ReferenceOptions& o = out_.scenario.reference;
    const int type = r_.Choice(r_.Child(node, "type"), kReferenceTypes, 0);
    r_.CheckKeys(node, kReferenceKeys[type],
                 MisplacedKey(kReferenceKeys, kReferenceTypes, type, "a reference"));
    o.type = static_cast<ReferenceOptions::Type>(type);
    json& out = out_.resolved["reference"] = {{"type", kReferenceTypes[type]}};
    const auto num = [&](std::string_view key, double* x, Bound bound) {
      *x = r_.Number(r_.Child(node, key), *x, bound);
      out[std::string(key)] = *x;
    };
    if (o.type == ReferenceOptions::Type::kPaper) return;
    if (o.type == ReferenceOptions::Type::kTable) {
      const JsonNode file_node = r_.Child(node, "file");
      if (!file_node.present()) r_.Fail(file_node.path, "a csv reference needs a \"file\"");
      const fs::path file = FilePath(file_node);
      out_.input_files.push_back({"the reference.file", file.string()});
      o.table = ReadReferenceTable(file_node.path, file.string());
      out["file"] = file.string();
      return;
    }
    num("x0", &o.x0, Bound::kAny);
    num("y0", &o.y0, Bound::kAny);
    num("psi0", &o.psi0, Bound::kAny);
    if (o.type == ReferenceOptions::Type::kCircle) {
      num("radius", &o.radius, Bound::kPositive);
      num("speed", &o.speed, Bound::kPositive);
      o.clockwise = r_.Bool(r_.Child(node, "clockwise"), o.clockwise);
      out["clockwise"] = o.clockwise;
    } else {
      // Zero speed is a fixed set point: station keeping.
      num("speed", &o.speed, Bound::kNonNegative);
    }
  }

  // t,xd,yd,psid (other columns ignored, so a `simulate` log replays its
  // own reference), t strictly increasing, at least 4 rows. ψ_d is
  // unwrapped: a table written modulo 2π would otherwise put a ±2π step,
  // and an impulse in ψ̇_d, into the reference.
  std::shared_ptr<const CubicSpline3> ReadReferenceTable(const JsonPath& path,
                                                         const std::string& file) {
    try {
      const CsvTable table = CsvTable::ReadFile(file);
      std::vector<double> t = table.Numeric("t");
      const std::vector<double> x = table.Numeric("xd"), y = table.Numeric("yd"),
                                psi = table.Numeric("psid");
      if (t.size() < 4)
        throw CsvError(file + ": " + std::to_string(t.size()) +
                       " data rows; a csv reference needs at least 4 (a cubic spline)");
      CheckStrictlyIncreasing(table, t);
      std::vector<Eigen::Vector3d> r(t.size());
      double turns = 0.0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (i > 0) {
          const double jump = psi[i] - psi[i - 1];
          turns -= 2.0 * std::numbers::pi * std::round(jump / (2.0 * std::numbers::pi));
        }
        r[i] = {x[i], y[i], psi[i] + turns};
      }
      return std::make_shared<const CubicSpline3>(std::move(t), std::move(r));
    } catch (const CsvError& e) {
      r_.Fail(path, e.what());
    }
  }

  void ReadController(const JsonNode& node) {
    r_.ExpectObject(node);
    ControllerOptions& c = out_.scenario.controller;
    const int type = r_.Choice(r_.Child(node, "type"), kControllerTypes, 0);
    c.type = static_cast<ControllerOptions::Type>(type);
    const std::array<Keys, 3> variants = {Keys(kAdrcKeys), Keys(kOpenLoopKeys), Keys(kPidKeys)};
    r_.CheckKeys(node, variants[type],
                 MisplacedKey(variants, kControllerTypes, type, "a controller"));
    if (c.type == ControllerOptions::Type::kAdrc) {
      ReadAdrc(node);
    } else if (c.type == ControllerOptions::Type::kPid) {
      ReadPid(node);
    } else {
      ReadOpenLoop(node);
    }
  }

  // equations.md §15: omegac (15.4) or explicit kp, ki, kd (all three),
  // omegaf, an optional tt; each a number or one per channel.
  void ReadPid(const JsonNode& node) {
    PidOptions& p = out_.scenario.controller.pid;
    const auto vec3 = [&](std::string_view key, const std::array<double, 3>& fallback, Bound b) {
      const Eigen::Vector3d d(fallback[0], fallback[1], fallback[2]);
      return ToArray(r_.Vector3(r_.Child(node, key), d, b, true));
    };
    p.omegaf = vec3("omegaf", p.omegaf, Bound::kPositive);
    const std::array<std::string_view, 3> gain_keys = {"kp", "ki", "kd"};
    int given = 0;
    for (std::string_view key : gain_keys) given += r_.Child(node, key).present();
    if (given != 0 && given != 3) {
      std::string missing;
      for (std::string_view key : gain_keys)
        if (!r_.Child(node, key).present()) missing += (missing.empty() ? "" : ", ") + Quoted(key);
      r_.Fail(node.path, "a pid controller takes all three of \"kp\", \"ki\", \"kd\" or none; " +
                             missing + " missing");
    }
    if (given == 3 && r_.Child(node, "omegac").present())
      r_.Fail(node.path.Key("omegac"), "not used with explicit kp, ki, kd (give one or the other)");
    if (given == 3) {
      const std::array<double, 3> zero{};
      p.gains = PidOptions::Explicit{vec3("kp", zero, Bound::kPositive),
                                     vec3("ki", zero, Bound::kNonNegative),
                                     vec3("kd", zero, Bound::kNonNegative)};
    } else {
      p.omegac = vec3("omegac", p.omegac, Bound::kPositive);
    }
    if (r_.Child(node, "tt").present()) p.tt = vec3("tt", {}, Bound::kPositive);
    json& out = out_.resolved["controller"] = {{"type", "pid"}};
    out["omegac"] = p.gains ? json(nullptr) : ToJson(p.omegac);
    out["omegaf"] = ToJson(p.omegaf);
    out["tt"] = p.tt ? ToJson(*p.tt) : json(nullptr);
    for (int g = 0; g < 3; ++g)
      out[std::string(gain_keys[g])] = p.gains ? ToJson(g == 0   ? p.gains->kp
                                                        : g == 1 ? p.gains->ki
                                                                 : p.gains->kd)
                                               : json(nullptr);
    ReadActuation(node, &out);
  }

  void ReadAdrc(const JsonNode& node) {
    AdrcOptions& a = out_.scenario.controller.adrc;
    a.observer = static_cast<ObserverKind>(
        r_.Choice(r_.Child(node, "observer"), kObservers, static_cast<int>(a.observer)));
    // geso_order and omegad are read (and checked) whatever the observer,
    // so that `--set controller.observer=…` can switch variants on a file
    // that carries either; each observer uses what it models.
    const JsonNode order = r_.Child(node, "geso_order");
    a.geso_order = static_cast<int>(r_.Integer(order, a.geso_order, 1, kMaxGesoOrder));
    const auto vec3 = [&](std::string_view key, const std::array<double, 3>& fallback) {
      const Eigen::Vector3d d(fallback[0], fallback[1], fallback[2]);
      return ToArray(r_.Vector3(r_.Child(node, key), d, Bound::kPositive, true));
    };
    a.omega0 = vec3("omega0", a.omega0);
    a.omegac = vec3("omegac", a.omegac);
    const JsonNode omegad = r_.Child(node, "omegad");
    if (omegad.present()) a.omegad = ReadOmegad(omegad);
    a.form = static_cast<ObserverForm>(
        r_.Choice(r_.Child(node, "observer_form"), kForms, static_cast<int>(a.form)));
    a.b0 = r_.Number(r_.Child(node, "b0"), a.b0, Bound::kPositive);
    CheckObserverStates(a, order.path, omegad.path);
    json& resolved = out_.resolved["controller"] = ResolvedAdrc(a);
    ReadActuation(node, &resolved);
  }

  // What every closed-loop controller shares: the mapping, the feedforward
  // and the actuator limits (equations.md §6, §14).
  void ReadActuation(const JsonNode& node, json* resolved) {
    ControllerOptions& c = out_.scenario.controller;
    c.mapping = static_cast<InputMapping>(
        r_.Choice(r_.Child(node, "mapping"), kMappings, static_cast<int>(c.mapping)));
    c.feedforward = r_.Bool(r_.Child(node, "feedforward"), c.feedforward);
    const auto limit = [&](std::string_view key, std::optional<Eigen::Vector3d>* out) {
      const JsonNode n = r_.Child(node, key);
      if (n.present()) *out = r_.Vector3(n, Eigen::Vector3d::Zero(), Bound::kPositive, true);
      (*resolved)[std::string(key)] = *out ? ToJson(**out) : json(nullptr);
    };
    limit("tau_max", &c.tau_max);
    limit("tau_rate_max", &c.tau_rate_max);
    (*resolved)["mapping"] = kMappings[static_cast<int>(c.mapping)];
    (*resolved)["feedforward"] = c.feedforward;
  }

  // The runtime is compiled for at most kMaxObserverStates states; say
  // which key pushed the observer past it.
  void CheckObserverStates(const AdrcOptions& a, const JsonPath& order,
                           const JsonPath& omegad) const {
    const int states = StateCount(a.ChannelSpec(0));
    if (states > kMaxObserverStates) {
      const bool poly = IsPolynomialVariant(a.observer);
      const JsonPath where = poly ? order : omegad;
      r_.Fail(where,
              std::string(poly ? "geso_order " + std::to_string(a.geso_order)
                               : std::to_string(a.omegad[0].size()) + " frequencies per channel") +
                  " give " + ObserverName(a.observer) + " " + std::to_string(states) +
                  " states; at most " + std::to_string(kMaxObserverStates) + " are supported");
    }
  }

  static json ResolvedAdrc(const AdrcOptions& a) {
    json out = {{"type", "adrc"}};
    out["observer"] = kObservers[static_cast<int>(a.observer)];
    out["geso_order"] = a.geso_order;
    out["omega0"] = ToJson(a.omega0);
    out["omegac"] = ToJson(a.omegac);
    out["omegad"] = json::array();
    for (const std::vector<double>& w : a.omegad) out["omegad"].push_back(w);
    out["observer_form"] = kForms[static_cast<int>(a.form)];
    out["b0"] = a.b0;
    return out;
  }

  // omegad: a number (one frequency, all channels); an array of 3 numbers
  // (one per channel); an array of 3 arrays (a list per channel); or a
  // flat array of another length (a list shared by the channels).
  std::array<std::vector<double>, 3> ReadOmegad(const JsonNode& node) {
    const std::string expected =
        "a number > 0, an array of numbers > 0, or an array of 3 arrays of numbers > 0";
    const json& v = *node.value;
    std::array<std::vector<double>, 3> out;
    if (v.is_number()) {
      const double w = r_.Number(node, 1.0, Bound::kPositive);
      for (auto& c : out) c = {w};
      return out;
    }
    if (!v.is_array()) r_.Fail(node.path, JsonReader::Show(v) + " must be " + expected);
    if (v.empty()) r_.Fail(node.path, "needs at least one frequency");
    const auto list = [&](const JsonNode& n) {
      std::vector<double> w;
      for (std::size_t j = 0; j < n.value->size(); ++j)
        w.push_back(r_.Number({&(*n.value)[j], n.path.Index(j)}, 1.0, Bound::kPositive));
      return w;
    };
    const bool nested = v[0].is_array();
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].is_array() != nested)
        r_.Fail(node.path.Index(i),
                JsonReader::Show(v[i]) + " must be " +
                    (nested ? "an array (omegad mixes numbers and arrays)" : "a number > 0"));
    if (nested) {
      if (v.size() != 3)
        r_.Fail(node.path,
                "has " + std::to_string(v.size()) + " frequency lists; expected 3 (x, y, psi)");
      for (int i = 0; i < 3; ++i) {
        const JsonNode c{&v[i], node.path.Index(i)};
        if (v[i].empty()) r_.Fail(c.path, "needs at least one frequency");
        out[i] = list(c);
      }
      for (int i = 1; i < 3; ++i)
        if (out[i].size() != out[0].size())
          r_.Fail(node.path.Index(i), "has " + std::to_string(out[i].size()) +
                                          " frequencies; every channel needs the same number (" +
                                          std::to_string(out[0].size()) + " in channel x)");
      return out;
    }
    const std::vector<double> w = list(node);
    if (w.size() == 3) {
      for (int i = 0; i < 3; ++i) out[i] = {w[i]};
    } else {
      out.fill(w);
    }
    return out;
  }

  void ReadOpenLoop(const JsonNode& node) {
    OpenLoopOptions& o = out_.scenario.controller.open_loop;
    json& out = out_.resolved["controller"] = {{"type", "open_loop"}};
    const JsonNode csv = r_.Child(node, "input_csv"), ex = r_.Child(node, "excitation");
    if (csv.present() == ex.present())
      r_.Fail(node.path, std::string("an open_loop controller needs exactly one of \"input_csv\" "
                                     "and \"excitation\"; ") +
                             (csv.present() ? "both are given" : "neither is given"));
    if (csv.present()) {
      const fs::path file = FilePath(csv);
      out_.input_files.push_back({"the controller.input_csv", file.string()});
      o.schedule = ReadSchedule(csv.path, file.string());
      out["input_csv"] = file.string();
      return;
    }
    r_.ExpectObject(ex);
    r_.CheckKeys(ex, kExcitationKeys);
    ExcitationOptions& e = o.excitation;
    e.type = static_cast<ExcitationOptions::Type>(
        r_.Choice(r_.Child(ex, "type"), kExcitationTypes, static_cast<int>(e.type)));
    e.offset = r_.Vector3(r_.Child(ex, "offset"), e.offset, Bound::kAny, false);
    e.amplitude = r_.Vector3(r_.Child(ex, "amplitude"), e.amplitude, Bound::kNonNegative, false);
    e.omega_min = r_.Number(r_.Child(ex, "omega_min"), e.omega_min, Bound::kPositive);
    const JsonNode omax = r_.Child(ex, "omega_max");
    e.omega_max = r_.Number(omax, e.omega_max, Bound::kPositive);
    if (!(e.omega_max > e.omega_min))
      r_.Fail(omax.path, JsonReader::ShowNumber(e.omega_max) + " must be > omega_min (" +
                             JsonReader::ShowNumber(e.omega_min) + ")");
    e.components =
        static_cast<int>(r_.Integer(r_.Child(ex, "components"), e.components, 1, kMaxComponents));
    e.seed = r_.Seed(r_.Child(ex, "seed"), e.seed);
    out["excitation"] = {{"type", kExcitationTypes[static_cast<int>(e.type)]},
                         {"offset", ToJson(e.offset)},
                         {"amplitude", ToJson(e.amplitude)},
                         {"omega_min", e.omega_min},
                         {"omega_max", e.omega_max},
                         {"components", e.components},
                         {"seed", e.seed}};
  }

  // t,tau_x,tau_y,tau_n (other columns ignored), t strictly increasing.
  InputSchedule ReadSchedule(const JsonPath& path, const std::string& file) {
    try {
      const CsvTable table = CsvTable::ReadFile(file);
      InputSchedule s;
      s.t = table.Numeric("t");
      const std::vector<double> x = table.Numeric("tau_x"), y = table.Numeric("tau_y"),
                                n = table.Numeric("tau_n");
      if (s.t.empty()) throw CsvError(file + ": no data rows after the header");
      CheckStrictlyIncreasing(table, s.t);
      s.tau_b.reserve(s.t.size());
      for (std::size_t i = 0; i < s.t.size(); ++i) s.tau_b.emplace_back(x[i], y[i], n[i]);
      return s;
    } catch (const CsvError& e) {
      r_.Fail(path, e.what());
    }
  }

  void ReadSim(const JsonNode& node) {
    r_.ExpectObject(node);
    r_.CheckKeys(node, kSimKeys);
    SimOptions& s = out_.scenario.sim;
    s.T = r_.Number(r_.Child(node, "T"), s.T, Bound::kPositive);
    // T / Ts is bounded by SimOptions::IsValid (kMaxSteps), checked with
    // the whole scenario.
    s.Ts = r_.Number(r_.Child(node, "Ts"), s.Ts, Bound::kPositive);
    s.substeps =
        static_cast<int>(r_.Integer(r_.Child(node, "substeps"), s.substeps, 1, kMaxSubsteps));
    s.error_bound =
        r_.Vector3(r_.Child(node, "error_bound"), s.error_bound, Bound::kPositive, false);
    s.velocity_bound =
        r_.Number(r_.Child(node, "velocity_bound"), s.velocity_bound, Bound::kPositive);
    s.initial_state = r_.Numbers(r_.Child(node, "initial_state"), s.initial_state, 6);
    const JsonNode steady = r_.Child(node, "steady_start");
    out_.steady_start = r_.Number(steady, 0.5 * s.T, Bound::kNonNegative);
    if (!(out_.steady_start < s.T))
      r_.Fail(steady.path, JsonReader::ShowNumber(out_.steady_start) + " must be < sim.T (" +
                               JsonReader::ShowNumber(s.T) + ")");
    out_.resolved["sim"] = {{"T", s.T},
                            {"Ts", s.Ts},
                            {"substeps", s.substeps},
                            {"error_bound", ToJson(s.error_bound)},
                            {"velocity_bound", s.velocity_bound},
                            {"initial_state", ToJson(s.initial_state)},
                            {"steady_start", out_.steady_start}};
  }

  // A file named in the config: relative paths are relative to the config
  // file's directory, so a config and its data move together; a name that
  // came from --set is relative to where it was typed (PathAnchor).
  fs::path FilePath(const JsonNode& node) const {
    const fs::path given(r_.String(node, ""));
    if (given.empty()) r_.Fail(node.path, "empty path");
    fs::path base = base_dir_;
    for (const PathAnchor& a : anchors_)
      if (node.path.Within(a.path)) base = a.dir;
    return fs::absolute(given.is_absolute() ? given : base / given).lexically_normal();
  }

  JsonReader r_;
  fs::path base_dir_;
  std::span<const PathAnchor> anchors_;
  LoadedConfig out_;
};

}  // namespace

LoadedConfig ReadConfig(const json& document, const std::string& source, const fs::path& base_dir,
                        std::span<const PathAnchor> anchors) {
  return ConfigReader(source, base_dir, anchors).Read(document);
}

std::vector<PathAnchor> CommandLineAnchors(std::span<const ConfigOverride> overrides) {
  std::vector<PathAnchor> out;
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  for (const ConfigOverride& o : overrides) out.push_back({o.target, cwd});
  return out;
}

LoadedConfig LoadConfigText(std::string_view text, const std::string& source,
                            const fs::path& base_dir, std::span<const std::string> overrides) {
  // Malformed --set first: it is wrong whatever the file says.
  std::vector<ConfigOverride> parsed;
  for (const std::string& a : overrides) parsed.push_back(ParseOverride(a));
  json document = ParseJsonStrict(text, source);
  for (const ConfigOverride& o : parsed) ApplyOverride(o, &document);
  return ReadConfig(document, source, base_dir, CommandLineAnchors(parsed));
}

std::string ReadConfigFileText(const std::string& path, std::string_view kind) {
  const std::string file = std::string(kind) + " file";
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ConfigError(path + ": is a directory, not a " + file);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path + ": cannot open the " + file +
                      (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

LoadedConfig LoadConfigFile(const std::string& path, std::span<const std::string> overrides) {
  LoadedConfig c =
      LoadConfigText(ReadConfigFileText(path), path, fs::path(path).parent_path(), overrides);
  c.input_files.insert(c.input_files.begin(), {"the config file", path});
  return c;
}

}  // namespace usvtune
