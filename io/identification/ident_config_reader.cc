#include "io/identification/ident_config_reader.h"

#include <array>
#include <cmath>
#include <string_view>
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

constexpr std::array<std::string_view, 15> kTopKeys = {"segment_length", "holdout",
                                                       "substeps",       "channels",
                                                       "columns",        "noise_std",
                                                       "fixed",          "initial",
                                                       "bias",           "continuity_std_ratio",
                                                       "loss",           "solver",
                                                       "smoothing",      "sampling_tolerance",
                                                       "warnings"};
constexpr std::array<std::string_view, 2> kLossKeys = {"type", "scale"};
constexpr std::array<std::string_view, 3> kLossTypes = {"none", "huber", "cauchy"};
constexpr std::array<std::string_view, 5> kSolverKeys = {
    "max_iterations", "threads", "function_tolerance", "parameter_tolerance", "gradient_tolerance"};
constexpr std::array<std::string_view, 2> kSmoothingKeys = {"window", "order"};
constexpr std::array<std::string_view, 2> kWarningKeys = {"relative_std", "correlation"};

ordered_json Optional(const std::optional<double>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

// HullIdentifierOptions::IsValid's message starts with the field's C++
// name; the config spells some of them differently.
std::string ConfigPathOf(const std::string& why) {
  static constexpr std::pair<std::string_view, std::string_view> kPaths[] = {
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
  const std::string_view field = std::string_view(why).substr(0, why.find(':'));
  for (const auto& [from, to] : kPaths)
    if (field == from) return std::string(to) + why.substr(field.size());
  return why;  // substeps, fixed.m11, noise_std.x, …: the same in both
}

class IdentReader {
 public:
  explicit IdentReader(std::string source) : r_(std::move(source)) {}

  IdentConfig Read(const json& doc) {
    const JsonNode root = r_.Root(doc);
    r_.ExpectObject(root);
    r_.CheckKeys(root, kTopKeys);
    HullIdentifierOptions& o = out_.identifier;
    ordered_json& res = out_.resolved;

    o.segment_length_s =
        r_.Number(r_.Child(root, "segment_length"), o.segment_length_s, Bound::kPositive);
    o.holdout_fraction =
        r_.Number(r_.Child(root, "holdout"), o.holdout_fraction, Bound::kNonNegative);
    o.substeps =
        static_cast<int>(r_.Integer(r_.Child(root, "substeps"), o.substeps, 1, kMaxSubsteps));
    res["segment_length"] = o.segment_length_s;
    res["holdout"] = o.holdout_fraction;
    res["substeps"] = o.substeps;

    // channels: which to fit.
    const JsonNode ch = r_.Child(root, "channels");
    r_.ExpectArray(ch, "an array of channel names (x, y, psi, u, v, r)");
    if (ch.present()) {
      o.use.fill(false);
      if (ch.value->empty()) r_.Fail(ch.path, "[] must name at least one channel");
      for (std::size_t i = 0; i < ch.value->size(); ++i) {
        const JsonNode e{&(*ch.value)[i], ch.path.Index(i)};
        o.use[r_.Choice(e, kIdentChannelNames, 0)] = true;
      }
    }
    ordered_json used = ordered_json::array();
    for (int c = 0; c < kIdentChannels; ++c)
      if (o.use[c]) used.push_back(kIdentChannelNames[c]);
    res["channels"] = used;

    // columns: channel → CSV column; a named column is required.
    const JsonNode cols = r_.Child(root, "columns");
    r_.ExpectObject(cols, "an object of channel -> column name");
    r_.CheckKeys(cols, kIdentChannelNames);
    for (int c = 0; c < kIdentChannels; ++c) {
      const JsonNode e = r_.Child(cols, kIdentChannelNames[c]);
      if (e.present()) {
        out_.log.columns[c] = r_.String(e, "");
        if (out_.log.columns[c].empty()) r_.Fail(e.path, "\"\" is not a column name");
        out_.log.required[c] = o.use[c];
      }
      if (!o.use[c]) out_.log.columns[c].clear();
      res["columns"][std::string(kIdentChannelNames[c])] =
          out_.log.columns[c].empty() ? ordered_json(nullptr) : ordered_json(out_.log.columns[c]);
    }

    const JsonNode noise = r_.Child(root, "noise_std");
    r_.ExpectObject(noise, "an object of channel -> std");
    r_.CheckKeys(noise, kIdentChannelNames);
    for (int c = 0; c < kIdentChannels; ++c) {
      const JsonNode e = r_.Child(noise, kIdentChannelNames[c]);
      if (e.present()) o.noise_std[c] = r_.Number(e, 0.0, Bound::kPositive);
      res["noise_std"][std::string(kIdentChannelNames[c])] = Optional(o.noise_std[c]);
    }

    ReadParams(r_.Child(root, "fixed"), &o.fixed, res["fixed"]);
    ReadParams(r_.Child(root, "initial"), &o.initial, res["initial"]);

    o.estimate_bias = r_.Bool(r_.Child(root, "bias"), o.estimate_bias);
    res["bias"] = o.estimate_bias;
    o.continuity_std_ratio =
        r_.Number(r_.Child(root, "continuity_std_ratio"), o.continuity_std_ratio, Bound::kPositive);
    res["continuity_std_ratio"] = o.continuity_std_ratio;

    const JsonNode loss = r_.Child(root, "loss");
    r_.ExpectObject(loss);
    r_.CheckKeys(loss, kLossKeys);
    o.loss = static_cast<IdentLoss>(r_.Choice(r_.Child(loss, "type"), kLossTypes, 0));
    o.loss_scale = r_.Number(r_.Child(loss, "scale"), o.loss_scale, Bound::kPositive);
    res["loss"] = {{"type", kLossTypes[static_cast<int>(o.loss)]}, {"scale", o.loss_scale}};

    const JsonNode solver = r_.Child(root, "solver");
    r_.ExpectObject(solver);
    r_.CheckKeys(solver, kSolverKeys);
    o.max_iterations = static_cast<int>(
        r_.Integer(r_.Child(solver, "max_iterations"), o.max_iterations, 1, kMaxSolverIterations));
    o.threads =
        static_cast<int>(r_.Integer(r_.Child(solver, "threads"), o.threads, 1, kMaxThreads));
    o.function_tolerance =
        r_.Number(r_.Child(solver, "function_tolerance"), o.function_tolerance, Bound::kPositive);
    o.parameter_tolerance =
        r_.Number(r_.Child(solver, "parameter_tolerance"), o.parameter_tolerance, Bound::kPositive);
    o.gradient_tolerance =
        r_.Number(r_.Child(solver, "gradient_tolerance"), o.gradient_tolerance, Bound::kPositive);
    res["solver"] = {{"max_iterations", o.max_iterations},
                     {"threads", o.threads},
                     {"function_tolerance", o.function_tolerance},
                     {"parameter_tolerance", o.parameter_tolerance},
                     {"gradient_tolerance", o.gradient_tolerance}};

    const JsonNode sm = r_.Child(root, "smoothing");
    r_.ExpectObject(sm);
    r_.CheckKeys(sm, kSmoothingKeys);
    o.smoothing.window_s =
        r_.Number(r_.Child(sm, "window"), o.smoothing.window_s, Bound::kPositive);
    o.smoothing.order = static_cast<int>(
        r_.Integer(r_.Child(sm, "order"), o.smoothing.order, 2, kMaxSmoothingOrder));
    res["smoothing"] = {{"window", o.smoothing.window_s}, {"order", o.smoothing.order}};

    out_.log.sampling_tolerance = r_.Number(r_.Child(root, "sampling_tolerance"),
                                            out_.log.sampling_tolerance, Bound::kPositive);
    res["sampling_tolerance"] = out_.log.sampling_tolerance;

    const JsonNode w = r_.Child(root, "warnings");
    r_.ExpectObject(w);
    r_.CheckKeys(w, kWarningKeys);
    o.warn_relative_std =
        r_.Number(r_.Child(w, "relative_std"), o.warn_relative_std, Bound::kPositive);
    o.warn_correlation =
        r_.Number(r_.Child(w, "correlation"), o.warn_correlation, Bound::kPositive);
    res["warnings"] = {{"relative_std", o.warn_relative_std}, {"correlation", o.warn_correlation}};

    // The ranges are HullIdentifierOptions::IsValid's; only the names are ours.
    std::string why;
    if (!o.IsValid(&why)) throw ConfigError(r_.source() + ": " + ConfigPathOf(why));
    const HullIdentifierOptions copy = o;
    out_.log.minimum_samples = [copy](double Ts) { return copy.MinimumSamples(Ts); };
    out_.log.needs = "one segment_length = " + JsonReader::ShowNumber(o.segment_length_s) +
                     " s segment plus holdout = " + JsonReader::ShowNumber(o.holdout_fraction) +
                     " (" + JsonReader::ShowNumber(100 * o.holdout_fraction) + " %)";
    return std::move(out_);
  }

 private:
  void ReadParams(const JsonNode& node,
                  std::array<std::optional<double>, HullParams::kSize>* values, ordered_json& res) {
    r_.ExpectObject(node, "an object of hull coefficients (m11, …, Nrr)");
    r_.CheckKeys(node, HullParams::kNames);
    res = ordered_json::object();
    for (int i = 0; i < HullParams::kSize; ++i) {
      const JsonNode e = r_.Child(node, HullParams::kNames[i]);
      if (e.present()) {
        (*values)[i] = r_.Number(e, 0.0, Bound::kPositive);
        res[std::string(HullParams::kNames[i])] = *(*values)[i];
      }
    }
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
