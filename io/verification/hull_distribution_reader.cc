#include "io/verification/hull_distribution_reader.h"

#include "io/config_reader.h"
#include "io/json_reader.h"

namespace usvtune {
namespace {

using nlohmann::json;
constexpr int P = HullParams::kSize;

constexpr std::string_view kNoCovariance =
    " (the hull has no covariance: identify could not estimate it, so it cannot be drawn)";

// A number that must be given: null here means identify wrote NaN.
double Required(const JsonReader& r, const JsonNode& parent, std::string_view key, Bound bound) {
  const JsonNode n = r.Child(parent, key);
  if (!n.value) r.Fail(n.path, "missing" + std::string(kNoCovariance));
  if (n.value->is_null()) r.Fail(n.path, "null" + std::string(kNoCovariance));
  return r.Number(n, 0.0, bound);
}

HullCovariance ReadCorrelation(const JsonReader& r, const JsonNode& root) {
  const JsonNode c = r.Child(root, "correlation");
  if (!c.present()) r.Fail(c.path, "missing" + std::string(kNoCovariance));
  r.ExpectObject(c, "an object {\"names\": [9], \"matrix\": [[9] × 9]}");
  const JsonNode names = r.Child(c, "names");
  r.Require(c, "names");
  r.ExpectArray(names, "an array of the 9 coefficient names");
  if (names.value->size() != P) r.Fail(names.path, "must list the 9 coefficients m11 … Nrr");
  for (int i = 0; i < P; ++i)
    if (r.String({&(*names.value)[i], names.path.Index(i)}, "") != HullParams::kNames[i])
      r.Fail(names.path.Index(i), "must be \"" + std::string(HullParams::kNames[i]) +
                                      "\" (the order m11, m22, m33, Xu, Yv, Nr, Xuu, Yvv, Nrr)");
  const JsonNode m = r.Child(c, "matrix");
  r.Require(c, "matrix");
  r.ExpectArray(m, "a 9 × 9 array of numbers");
  if (m.value->size() != P) r.Fail(m.path, "must have 9 rows");
  HullCovariance out;
  for (int i = 0; i < P; ++i) {
    const JsonNode row{&(*m.value)[i], m.path.Index(i)};
    r.ExpectArray(row, "an array of 9 numbers");
    if (row.value->size() != P) r.Fail(row.path, "must have 9 numbers");
    for (int j = 0; j < P; ++j) {
      const JsonNode x{&(*row.value)[j], row.path.Index(j)};
      if (x.value->is_null()) r.Fail(x.path, "null" + std::string(kNoCovariance));
      out(i, j) = r.Number(x, 0.0);
    }
  }
  return out;
}

}  // namespace

HullDistribution ReadHullDistributionText(std::string_view text, const std::string& source) {
  const json doc = ParseJsonStrict(text, source);
  const JsonReader r(source);
  const JsonNode root = r.Root(doc);
  r.ExpectObject(root, "an object (a hull.json written by usvtune identify)");
  r.Require(root, "params");
  const JsonNode params = r.Child(root, "params");
  r.ExpectObject(params, "an object of hull coefficients (m11, …, Nrr)");
  const JsonNode std_dev = r.Child(root, "std");
  if (!std_dev.present()) r.Fail(std_dev.path, "missing" + std::string(kNoCovariance));
  r.ExpectObject(std_dev, "an object of standard deviations (m11, …, Nrr)");
  HullParams mean;
  std::array<double, P> std{};
  for (int i = 0; i < P; ++i) {
    mean[i] = Required(r, params, HullParams::kNames[i], Bound::kPositive);
    std[i] = Required(r, std_dev, HullParams::kNames[i], Bound::kNonNegative);
  }
  const HullDistribution d =
      HullDistribution::FromStdAndCorrelation(mean, std, ReadCorrelation(r, root));
  std::string error;
  if (!d.IsValid(&error))
    throw ConfigError(source + ": " + error + " (Σ = D R D from std and correlation)");
  return d;
}

HullDistribution LoadHullDistributionFile(const std::string& path) {
  return ReadHullDistributionText(ReadConfigFileText(path, "hull"), path);
}

}  // namespace usvtune
