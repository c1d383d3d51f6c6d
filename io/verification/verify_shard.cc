#include "io/verification/verify_shard.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/scenario_partition.h"
#include "io/atomic_file.h"
#include "io/config_reader.h"
#include "io/json_path.h"

namespace usvtune {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "usvtune-verify-shard-1";

// Every field of a run, in the file's order; `f` gets each by reference,
// so one list serves writing and reading. A field added to MonteCarloRun
// (or RunSummary, RunStatus) must be added here, else the merge loses it.
template <class F>
void ForEachField(MonteCarloRun& r, F&& f) {
  for (RunStatus* s : {&r.status, &r.summary.status}) {
    f(s->stable);
    f(s->failure);
    f(s->t_fail);
    f(s->samples);
  }
  f(r.summary.steady_start);
  for (ChannelMetrics& c : r.summary.channel) {
    f(c.rms_error);
    f(c.max_steady_error);
    f(c.iae);
    f(c.effort);
    f(c.tau_rms);
  }
  for (double& x : r.summary.state_min) f(x);
  for (double& x : r.summary.state_max) f(x);
  for (double& x : r.max_error) f(x);
  for (double& x : r.peak_tau) f(x);
  f(r.saturated_fraction);
  f(r.severity);
}

nlohmann::ordered_json Encode(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;  // nlohmann writes the shortest text that reads back to x
}

// Reads one field of a run; false when `v` is not of its kind.
bool Decode(const json& v, bool& out) {
  if (!v.is_boolean()) return false;
  out = v.get<bool>();
  return true;
}
bool Decode(const json& v, long& out) {
  if (!v.is_number_integer()) return false;
  out = v.get<long>();
  return true;
}
bool Decode(const json& v, RunFailure& out) {
  if (!v.is_number_integer()) return false;
  const long k = v.get<long>();
  if (k < 0 || k > static_cast<long>(RunFailure::kVelocityBound)) return false;
  out = static_cast<RunFailure>(k);
  return true;
}
bool Decode(const json& v, double& out) {
  if (v.is_number()) {
    out = v.get<double>();
    return true;
  }
  if (v == "nan")
    out = std::numeric_limits<double>::quiet_NaN();
  else if (v == "inf")
    out = std::numeric_limits<double>::infinity();
  else if (v == "-inf")
    out = -std::numeric_limits<double>::infinity();
  else
    return false;
  return true;
}

void Fnv1a(std::string_view bytes, std::uint64_t* h) {
  for (const char c : bytes) {
    *h ^= static_cast<unsigned char>(c);
    *h *= 0x100000001b3ULL;
  }
}

}  // namespace

std::string VerifyConfigHash(const VerifyConfig& config, const std::string& gains_path) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  // Each part with its length first, so that bytes cannot move between parts.
  const auto part = [&h](std::string_view bytes) {
    Fnv1a(std::to_string(bytes.size()) + ":", &h);
    Fnv1a(bytes, &h);
  };
  part(config.scenario.resolved.dump());
  part(config.resolved_uncertainty.dump());
  for (const NamedPath& f : config.input_files) part(ReadConfigFileText(f.path, f.role));
  part(gains_path.empty() ? "" : ReadConfigFileText(gains_path, "gains"));
  char text[32];
  std::snprintf(text, sizeof(text), "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return text;
}

void WriteVerifyShard(const std::filesystem::path& file, const VerifyShard& s) {
  const auto [first, end] = ContiguousBlock(static_cast<int>(s.samples), s.shards, s.shard);
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["config"] = s.config;
  j["gains"] = s.gains;
  j["variant"] = s.variant;
  j["samples"] = s.samples;
  j["seed"] = s.seed;
  j["config_hash"] = s.config_hash;
  j["shard"] = s.shard;
  j["shards"] = s.shards;
  j["first"] = first;
  j["end"] = end;
  j["runs"] = nlohmann::ordered_json::array();
  for (MonteCarloRun r : s.runs) {
    nlohmann::ordered_json fields = nlohmann::ordered_json::array();
    ForEachField(r, [&fields](auto& v) {
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>)
        fields.push_back(Encode(v));
      else if constexpr (std::is_same_v<std::decay_t<decltype(v)>, RunFailure>)
        fields.push_back(static_cast<int>(v));
      else
        fields.push_back(v);
    });
    j["runs"].push_back(fields);
  }
  // One run per line: a shard of 10⁴ runs stays readable.
  std::string text = "{\n";
  bool comma = false;
  for (const auto& [key, value] : j.items()) {
    if (comma) text += ",\n";
    comma = true;
    text += "  " + nlohmann::ordered_json(key).dump() + ": ";
    if (key != "runs") {
      text += value.dump();
      continue;
    }
    text += "[";
    for (std::size_t i = 0; i < value.size(); ++i)
      text += (i ? ",\n    " : "\n    ") + value[i].dump();
    text += value.empty() ? "]" : "\n  ]";
  }
  text += "\n}\n";
  WriteFileAtomically(file.string(), text);
}

VerifyShard ReadVerifyShard(const std::string& file) {
  const auto fail = [&file](const std::string& field, const std::string& what) {
    throw ConfigError(file + ": " + field + ": " + what);
  };
  json j;
  try {
    j = json::parse(ReadConfigFileText(file, "shard"));
  } catch (const json::parse_error& e) {
    throw ConfigError(file + ": not a verify shard file (invalid JSON: " + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    fail("format", std::string("expected \"") + kFormat + "\" (a `usvtune verify --shard` file)");
  const auto text = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string()) fail(key, "expected a string");
    return j[key].get<std::string>();
  };
  const auto integer = [&](const char* key, long long lo, long long hi) {
    if (!j.contains(key) || !j[key].is_number_integer()) fail(key, "expected an integer");
    const long long v = j[key].get<long long>();
    if (v < lo || v > hi)
      fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "], got " + std::to_string(v));
    return v;
  };
  VerifyShard s;
  s.config = text("config");
  s.gains = text("gains");
  s.variant = text("variant");
  s.config_hash = text("config_hash");
  s.samples = integer("samples", 1, std::numeric_limits<int>::max());
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) fail("seed", "expected an integer");
  s.seed = j["seed"].get<std::uint64_t>();
  s.shards = static_cast<int>(integer("shards", 1, std::numeric_limits<int>::max()));
  s.shard = static_cast<int>(integer("shard", 0, s.shards - 1));
  const auto [first, end] = ContiguousBlock(static_cast<int>(s.samples), s.shards, s.shard);
  integer("first", first, first);
  integer("end", end, end);
  if (!j.contains("runs") || !j["runs"].is_array()) fail("runs", "expected an array");
  const json& runs = j["runs"];
  if (runs.size() != static_cast<std::size_t>(end - first))
    fail("runs", "expected " + std::to_string(end - first) + " runs (draws " +
                     std::to_string(first) + " to " + std::to_string(end - 1) + "), got " +
                     std::to_string(runs.size()));
  s.runs.resize(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string where = "runs." + std::to_string(i);
    if (!runs[i].is_array()) fail(where, "expected an array of the run's fields");
    std::size_t k = 0;
    ForEachField(s.runs[i], [&](auto& v) {
      if (k >= runs[i].size() || !Decode(runs[i][k], v))
        fail(where + "." + std::to_string(k), "expected a field of a MonteCarloRun");
      ++k;
    });
    if (k != runs[i].size())
      fail(where,
           "expected " + std::to_string(k) + " fields, got " + std::to_string(runs[i].size()));
  }
  return s;
}

}  // namespace usvtune
