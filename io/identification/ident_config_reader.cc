#include "io/identification/ident_config_reader.h"

#include <array>
#include <cmath>
#include <string_view>
#include <tuple>
#include <utility>

#include "io/config_overrides.h"
#include "io/config_reader.h"
#include "io/integer_limits.h"
#include "io/json_reader.h"

namespace usvtune {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Integer bounds (docs/config_reference.md). A Savitzky-Golay fit of order
// above ~10 follows the noise rather than smoothing it; 20 is generous.
constexpr long long kMaxSolverIterations = 1000000;
constexpr long long kMaxSmoothingOrder = 20;

constexpr std::array<std::string_view, 18> kTopKeys = {"segment_length", "holdout",
                                                       "substeps",       "channels",
                                                       "columns",        "noise_std",
                                                       "fixed",          "initial",
                                                       "bias",           "continuity_std_ratio",
                                                       "loss",           "solver",
                                                       "smoothing",      "sampling_tolerance",
                                                       "warnings",       "lower",
                                                       "upper",          "actuators"};
constexpr std::array<std::string_view, 5> kActuatorKeys = {"layout", "columns", "lever_arm",
                                                           "matrix", "thrust_curve"};
constexpr std::array<std::string_view, 2> kLayouts = {"twin", "matrix"};
constexpr std::array<std::string_view, 2> kThrustCurveKeys = {"k1", "k2"};
constexpr std::array<std::string_view, 2> kIdentifiableKeys = {"identify", "initial"};
constexpr std::array<std::string_view, 2> kLossKeys = {"type", "scale"};
constexpr std::array<std::string_view, 3> kLossTypes = {"none", "huber", "cauchy"};
constexpr std::array<std::string_view, 5> kSolverKeys = {
    "max_iterations", "threads", "function_tolerance", "parameter_tolerance", "gradient_tolerance"};
constexpr std::array<std::string_view, 2> kSmoothingKeys = {"window", "order"};
constexpr std::array<std::string_view, 1> kAutoWindow = {"auto"};
constexpr std::array<std::string_view, 2> kWarningKeys = {"relative_std", "correlation"};

ordered_json Optional(const std::optional<double>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

// The ident.json key of each HullIdentifierOptions field whose name in
// the config differs. IsValid owns the ranges and names the field; this
// table turns its message into the one the user reads, about the key.
constexpr std::pair<std::string_view, std::string_view> kConfigKeys[] = {
    {"segment_length_s", "segment_length"},
    {"holdout_fraction", "holdout"},
    {"use", "channels"},
    {"loss_scale", "loss.scale"},
    {"max_iterations", "solver.max_iterations"},
    {"threads", "solver.threads"},
    {"function_tolerance", "solver.function_tolerance"},
    {"parameter_tolerance", "solver.parameter_tolerance"},
    {"gradient_tolerance", "solver.gradient_tolerance"},
    {"smoothing.window_s", "smoothing.window"},
    {"warn_relative_std", "warnings.relative_std"},
    {"warn_correlation", "warnings.correlation"},
};

std::string ConfigPathOf(const std::string& why) {
  const std::string_view field = std::string_view(why).substr(0, why.find(':'));
  for (const auto& [from, to] : kConfigKeys)
    if (field == from) return std::string(to) + why.substr(field.size());
  return why;  // substeps, fixed.m11, noise_std.x, …: the same in both
}

// Reads each key into HullIdentifierOptions and LogReadOptions, and into
// `resolved` in the order of docs/config_reference.md. A number is read
// with its type only: its range is HullIdentifierOptions::IsValid's, checked
// once all are read. The integers keep their bounds here, as they must be
// checked before the narrowing to int.
class IdentReader {
 public:
  explicit IdentReader(std::string source) : r_(std::move(source)) {}

  IdentConfig Read(const json& doc) {
    const JsonNode root = r_.Root(doc);
    r_.ExpectObject(root);
    r_.CheckKeys(root, kTopKeys);
    ReadSegmentation(root);
    ReadChannels(r_.Child(root, "channels"));
    ReadColumns(r_.Child(root, "columns"));
    ReadNoiseStd(r_.Child(root, "noise_std"));
    ReadParams(r_.Child(root, "fixed"), &o().fixed, res()["fixed"]);
    ReadParams(r_.Child(root, "initial"), &o().initial, res()["initial"]);
    ReadParams(r_.Child(root, "lower"), &o().lower, res()["lower"]);
    ReadParams(r_.Child(root, "upper"), &o().upper, res()["upper"]);
    ReadBiasAndContinuity(root);
    ReadLoss(r_.Child(root, "loss"));
    ReadSolver(r_.Child(root, "solver"));
    ReadSmoothing(r_.Child(root, "smoothing"));
    ReadSamplingTolerance(root);
    ReadWarnings(r_.Child(root, "warnings"));
    ReadActuators(r_.Child(root, "actuators"));
    Validate();
    SetMinimumSamples();
    return std::move(out_);
  }

 private:
  HullIdentifierOptions& o() { return out_.identifier; }
  ordered_json& res() { return out_.resolved; }

  void ReadSegmentation(const JsonNode& root) {
    o().segment_length_s = r_.Number(r_.Child(root, "segment_length"), o().segment_length_s);
    o().holdout_fraction = r_.Number(r_.Child(root, "holdout"), o().holdout_fraction);
    o().substeps =
        static_cast<int>(r_.Integer(r_.Child(root, "substeps"), o().substeps, 1, kMaxSubsteps));
    res()["segment_length"] = o().segment_length_s;
    res()["holdout"] = o().holdout_fraction;
    res()["substeps"] = o().substeps;
  }

  // Which channels to fit.
  void ReadChannels(const JsonNode& ch) {
    r_.ExpectArray(ch, "an array of channel names (x, y, psi, u, v, r)");
    if (ch.present()) {
      o().use.fill(false);
      for (std::size_t i = 0; i < ch.value->size(); ++i) {
        const JsonNode e{&(*ch.value)[i], ch.path.Index(i)};
        o().use[r_.Choice(e, kIdentChannelNames, 0)] = true;
      }
    }
    ordered_json used = ordered_json::array();
    for (int c = 0; c < kIdentChannels; ++c)
      if (o().use[c]) used.push_back(kIdentChannelNames[c]);
    res()["channels"] = used;
  }

  // Channel → CSV column; a named column is required.
  void ReadColumns(const JsonNode& cols) {
    r_.ExpectObject(cols, "an object of channel -> column name");
    r_.CheckKeys(cols, kIdentChannelNames);
    for (int c = 0; c < kIdentChannels; ++c) {
      const JsonNode e = r_.Child(cols, kIdentChannelNames[c]);
      if (e.present()) {
        out_.log.columns[c] = r_.String(e, "");
        if (out_.log.columns[c].empty()) r_.Fail(e.path, "\"\" is not a column name");
        out_.log.required[c] = o().use[c];
      }
      if (!o().use[c]) out_.log.columns[c].clear();
      res()["columns"][std::string(kIdentChannelNames[c])] =
          out_.log.columns[c].empty() ? ordered_json(nullptr) : ordered_json(out_.log.columns[c]);
    }
  }

  void ReadNoiseStd(const JsonNode& noise) {
    r_.ExpectObject(noise, "an object of channel -> std");
    r_.CheckKeys(noise, kIdentChannelNames);
    for (int c = 0; c < kIdentChannels; ++c) {
      const JsonNode e = r_.Child(noise, kIdentChannelNames[c]);
      if (e.present()) o().noise_std[c] = r_.Number(e, 0.0);
      res()["noise_std"][std::string(kIdentChannelNames[c])] = Optional(o().noise_std[c]);
    }
  }

  void ReadParams(const JsonNode& node,
                  std::array<std::optional<double>, HullParams::kSize>* values, ordered_json& res) {
    r_.ExpectObject(node, "an object of hull coefficients (m11, …, Nrr)");
    r_.CheckKeys(node, HullParams::kNames);
    res = ordered_json::object();
    for (int i = 0; i < HullParams::kSize; ++i) {
      const JsonNode e = r_.Child(node, HullParams::kNames[i]);
      if (e.present()) {
        (*values)[i] = r_.Number(e, 0.0);
        res[std::string(HullParams::kNames[i])] = *(*values)[i];
      }
    }
  }

  void ReadBiasAndContinuity(const JsonNode& root) {
    o().estimate_bias = r_.Bool(r_.Child(root, "bias"), o().estimate_bias);
    res()["bias"] = o().estimate_bias;
    o().continuity_std_ratio =
        r_.Number(r_.Child(root, "continuity_std_ratio"), o().continuity_std_ratio);
    res()["continuity_std_ratio"] = o().continuity_std_ratio;
  }

  void ReadLoss(const JsonNode& loss) {
    r_.ExpectObject(loss);
    r_.CheckKeys(loss, kLossKeys);
    o().loss = static_cast<IdentLoss>(r_.Choice(r_.Child(loss, "type"), kLossTypes, 0));
    o().loss_scale = r_.Number(r_.Child(loss, "scale"), o().loss_scale);
    res()["loss"] = {{"type", kLossTypes[static_cast<int>(o().loss)]}, {"scale", o().loss_scale}};
  }

  void ReadSolver(const JsonNode& solver) {
    r_.ExpectObject(solver);
    r_.CheckKeys(solver, kSolverKeys);
    HullIdentifierOptions& o = this->o();
    o.max_iterations = static_cast<int>(
        r_.Integer(r_.Child(solver, "max_iterations"), o.max_iterations, 1, kMaxSolverIterations));
    o.threads =
        static_cast<int>(r_.Integer(r_.Child(solver, "threads"), o.threads, 1, kMaxThreads));
    o.function_tolerance = r_.Number(r_.Child(solver, "function_tolerance"), o.function_tolerance);
    o.parameter_tolerance =
        r_.Number(r_.Child(solver, "parameter_tolerance"), o.parameter_tolerance);
    o.gradient_tolerance = r_.Number(r_.Child(solver, "gradient_tolerance"), o.gradient_tolerance);
    res()["solver"] = {{"max_iterations", o.max_iterations},
                       {"threads", o.threads},
                       {"function_tolerance", o.function_tolerance},
                       {"parameter_tolerance", o.parameter_tolerance},
                       {"gradient_tolerance", o.gradient_tolerance}};
  }

  void ReadSmoothing(const JsonNode& sm) {
    r_.ExpectObject(sm);
    r_.CheckKeys(sm, kSmoothingKeys);
    SmoothingOptions& s = o().smoothing;
    // "auto" (the default) or a fixed window in seconds (> 0, checked by IsValid).
    const JsonNode window = r_.Child(sm, "window");
    if (window.present() && window.value->is_string()) {
      r_.Choice(window, kAutoWindow, 0);
      s.window_s.reset();
    } else if (window.present()) {
      s.window_s = r_.Number(window, 0.0);
    }
    s.order = static_cast<int>(r_.Integer(r_.Child(sm, "order"), s.order, 2, kMaxSmoothingOrder));
    res()["smoothing"] = {{"window", s.window_s ? ordered_json(*s.window_s) : ordered_json("auto")},
                          {"order", s.order}};
  }

  // A log-reader option, not the identifier's: its range is checked here.
  void ReadSamplingTolerance(const JsonNode& root) {
    out_.log.sampling_tolerance = r_.Number(r_.Child(root, "sampling_tolerance"),
                                            out_.log.sampling_tolerance, Bound::kPositive);
    res()["sampling_tolerance"] = out_.log.sampling_tolerance;
  }

  void ReadWarnings(const JsonNode& w) {
    r_.ExpectObject(w);
    r_.CheckKeys(w, kWarningKeys);
    o().warn_relative_std = r_.Number(r_.Child(w, "relative_std"), o().warn_relative_std);
    o().warn_correlation = r_.Number(r_.Child(w, "correlation"), o().warn_correlation);
    res()["warnings"] = {{"relative_std", o().warn_relative_std},
                         {"correlation", o().warn_correlation}};
  }

  // A value given as a number, or as {"identify": bool, "initial": number}
  // when it may be fitted (equations.md §13.8); `resolved` keeps the form.
  struct Identifiable {
    double value = 0.0;
    bool identify = false;
    ordered_json resolved;
  };
  Identifiable ReadIdentifiable(const JsonNode& n, double fallback, Bound bound) {
    Identifiable out;
    if (n.present() && n.value->is_object()) {
      r_.CheckKeys(n, kIdentifiableKeys);
      r_.Require(n, "initial");
      out.value = r_.Number(r_.Child(n, "initial"), 0.0, bound);
      out.identify = r_.Bool(r_.Child(n, "identify"), false);
      out.resolved = {{"identify", out.identify}, {"initial", out.value}};
    } else {
      out.value = r_.Number(n, fallback, bound);
      out.resolved = out.value;
    }
    return out;
  }

  // An identified thrust gain scales every input: with no coefficient held
  // at a nonzero value, it and the nine coefficients are determined only
  // up to a common factor (equations.md §13.8), which no data can fix.
  void RequireScaleFixed(const JsonNode& identify) {
    for (const std::optional<double>& v : o().fixed)
      if (v && *v != 0.0) return;
    r_.Fail(identify.path,
            "is true, but the thrust gain scales every force, so it and the nine hull "
            "coefficients are determined only up to a common factor: fix m11 or m33 (or another "
            "coefficient) at its known value in \"fixed\", or give the thrust curve without "
            "\"identify\"");
  }

  // The actuator columns and their map to τ (equations.md §13.8).
  void ReadActuators(const JsonNode& a) {
    if (!a.present()) {
      res()["actuators"] = nullptr;
      return;
    }
    r_.ExpectObject(a);
    r_.CheckKeys(a, kActuatorKeys);
    r_.Require(a, "layout");
    r_.Require(a, "columns");
    const int layout = r_.Choice(r_.Child(a, "layout"), kLayouts, 0);
    const JsonNode cols = r_.Child(a, "columns");
    r_.ExpectArray(cols, "an array of actuator column names");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < cols.value->size(); ++i) {
      const JsonNode e{&(*cols.value)[i], cols.path.Index(i)};
      names.push_back(r_.String(e, ""));
      if (names.back().empty()) r_.Fail(e.path, "\"\" is not a column name");
    }
    ActuatorMapping m;
    ordered_json out;
    out["layout"] = kLayouts[layout];
    out["columns"] = names;
    const JsonNode lever = r_.Child(a, "lever_arm"), matrix = r_.Child(a, "matrix");
    if (layout == 0) {
      if (names.size() != 2)
        r_.Fail(cols.path, "has " + std::to_string(names.size()) +
                               " names; the twin layout needs 2 (left, right)");
      if (matrix.present()) r_.Fail(matrix.path, "is for layout \"matrix\", not \"twin\"");
      r_.Require(a, "lever_arm");
      const Identifiable b = ReadIdentifiable(lever, 0.0, Bound::kPositive);
      m = ActuatorMapping::Twin(names[0], names[1], b.value);
      m.identify_lever_arm = b.identify;
      out["lever_arm"] = b.resolved;
    } else {
      if (lever.present()) r_.Fail(lever.path, "is for layout \"twin\", not \"matrix\"");
      r_.Require(a, "matrix");
      r_.ExpectArray(matrix, "an array of 3 rows (tau_x, tau_y, tau_n)");
      if (matrix.value->size() != 3)
        r_.Fail(matrix.path, "has " + std::to_string(matrix.value->size()) +
                                 " rows; 3 are needed (tau_x, tau_y, tau_n)");
      m.columns = names;
      m.B.resize(3, static_cast<Eigen::Index>(names.size()));
      const Eigen::VectorXd none = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
      ordered_json rows = ordered_json::array();
      for (std::size_t j = 0; j < 3; ++j) {
        const JsonNode row{&(*matrix.value)[j], matrix.path.Index(j)};
        m.B.row(static_cast<Eigen::Index>(j)) =
            r_.Numbers(row, none, static_cast<int>(names.size())).transpose();
        ordered_json rj = ordered_json::array();
        for (Eigen::Index i = 0; i < m.B.cols(); ++i) rj.push_back(m.B(j, i));
        rows.push_back(rj);
      }
      out["matrix"] = rows;
    }
    const JsonNode curve = r_.Child(a, "thrust_curve");
    if (curve.present()) {
      r_.ExpectObject(curve);
      r_.CheckKeys(curve, kThrustCurveKeys);
      ThrustCurve c;
      const JsonNode n1 = r_.Child(curve, "k1"), n2 = r_.Child(curve, "k2");
      const Identifiable k1 = ReadIdentifiable(n1, 0.0, Bound::kAny);
      const Identifiable k2 = ReadIdentifiable(n2, 0.0, Bound::kAny);
      c.k1 = k1.value;
      c.k2 = k2.value;
      m.thrust_curve = c;
      m.identify_thrust_gain = k1.identify || k2.identify;
      // One gain scales the whole curve: a nonzero coefficient left given
      // would contradict it, and a zero one has nothing to scale.
      for (const auto& [k, node, name] : {std::tuple{&k1, &n1, "k2"}, std::tuple{&k2, &n2, "k1"}}) {
        if (k->identify && k->value == 0.0)
          r_.Fail(r_.Child(*node, "identify").path,
                  "is true for a coefficient of 0; a gain cannot scale it (give it a nonzero "
                  "\"initial\", or no \"identify\")");
        if (m.identify_thrust_gain && !k->identify && k->value != 0.0)
          r_.Fail(node->path, "is given while " + std::string(name) +
                                  " is identified: one thrust gain scales k1 and k2 together, so "
                                  "give both \"identify\": true (or this one 0)");
      }
      if (m.identify_thrust_gain) RequireScaleFixed(r_.Child(k1.identify ? n1 : n2, "identify"));
      out["thrust_curve"] = {{"k1", k1.resolved}, {"k2", k2.resolved}};
    } else {
      out["thrust_curve"] = nullptr;
    }
    std::string why;
    if (!m.IsValid(&why)) throw ConfigError(r_.source() + ": actuators." + why);
    o().input_gain = m.InputGain();
    out_.log.actuators = std::move(m);
    res()["actuators"] = out;
  }

  void Validate() {
    std::string why;
    if (!o().IsValid(&why)) throw ConfigError(r_.source() + ": " + ConfigPathOf(why));
  }

  // What the log reader checks each log's length against.
  void SetMinimumSamples() {
    const HullIdentifierOptions copy = o();
    out_.log.minimum_samples = [copy](double Ts) { return copy.MinimumSamples(Ts); };
    out_.log.needs = "one segment_length = " + JsonReader::ShowNumber(copy.segment_length_s) +
                     " s segment plus holdout = " + JsonReader::ShowNumber(copy.holdout_fraction) +
                     " (" + JsonReader::ShowNumber(100 * copy.holdout_fraction) + " %)";
  }

  JsonReader r_;
  IdentConfig out_;
};

}  // namespace

IdentConfig LoadIdentConfigText(std::string_view text, const std::string& source,
                                std::span<const std::string> overrides) {
  std::vector<ConfigOverride> parsed;
  for (const std::string& a : overrides) parsed.push_back(ParseOverride(a));
  json doc = ParseJsonStrict(text, source);
  for (const ConfigOverride& o : parsed) ApplyOverride(o, &doc);
  return IdentReader(source).Read(doc);
}

IdentConfig LoadIdentConfigFile(const std::string& path, std::span<const std::string> overrides) {
  if (path.empty()) return LoadIdentConfigText("{}", "(defaults)", overrides);
  IdentConfig c = LoadIdentConfigText(ReadConfigFileText(path), path, overrides);
  c.input_files.push_back({"the config file", path});
  return c;
}

}  // namespace usvtune
