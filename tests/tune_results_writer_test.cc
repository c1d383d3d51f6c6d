// The tune results file (io/tuning/tune_results_writer.h): the gains it
// writes read back through LoadTunedGainsFile (what `bench --gains` uses)
// bit for bit, its best_config is a config that runs the best variant's
// gains, and a scenario set gets one named breakdown per scenario.
#include "io/tuning/tune_results_writer.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/config_reader.h"
#include "io/tuning/tuned_gains_reader.h"
#include "testing/temp_dir.h"

namespace usvtune {
namespace {

// A short horizon, two variants (one with ωd), two named scenarios.
constexpr const char* kConfig = R"({
  "controller": {"observer": "HESO", "omega0": 10, "omegac": 2, "omegad": 1},
  "sim": {"T": 5},
  "tune": {
    "variants": ["LESO", "NHESO"],
    "global": {"evaluations": 8},
    "local": {"evaluations": 4},
    "scenarios": [
      {"name": "nominal", "set": []},
      {"name": "noisy", "set": ["noise.std=[0.01, 0.01, 0.002]", "noise.seed=2"]}
    ]
  }
})";

struct Tuned {
  TuneConfig config;
  TuneVariantsSummary results;
};

Tuned TuneShortConfig() {
  Tuned t{LoadTuneConfigText(kConfig, "tune.json", "."), {}};
  TuneVariantsOptions o;
  o.variants = t.config.variants;
  o.cost = t.config.cost;
  o.robust = t.config.robust;
  o.gains = t.config.gains;
  o.tuner = t.config.tuner;
  o.steady_start_s = t.config.scenarios.front().steady_start;
  std::vector<Scenario> set;
  for (const LoadedConfig& c : t.config.scenarios) set.push_back(c.scenario);
  t.results = TuneVariants(set, t.config.base.scenario.controller.adrc, o);
  return t;
}

bool SameBits(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(a)) == 0;
}

TEST(TuneResultsWriter, GainsReadBackBitForBit) {
  Tuned t = TuneShortConfig();
  ASSERT_EQ(t.results.variants.size(), 2u);
  // Values that a short decimal form would change in the last bit.
  t.results.variants[1].gains.omega0 = {1.0 / 3.0, std::nextafter(2.0, 3.0), 0.1 + 0.2};
  t.results.variants[1].gains.omegad = {std::sqrt(2.0), 1e-7 / 3.0, 12.345678901234567};

  const testing::TempDir dir;
  const std::string path = (dir.path() / "tuned.json").string();
  {
    std::ofstream out(path);
    WriteTuneResults(out, t.results, t.config, "tune.json");
  }
  const TunedGains read = LoadTunedGainsFile(path);
  ASSERT_EQ(read.by_variant.size(), 2u);
  for (const TunedVariant& r : t.results.variants) {
    const char* name = r.variant.name();
    ASSERT_EQ(read.by_variant.count(r.variant), 1u) << name;
    const Gains& g = read.by_variant.at(r.variant);
    EXPECT_TRUE(SameBits(g.omega0, r.gains.omega0)) << name;
    EXPECT_TRUE(SameBits(g.omegac, r.gains.omegac)) << name;
    EXPECT_EQ(read.has_omegad.at(r.variant), r.has_omegad) << name;
    if (r.has_omegad) {
      EXPECT_TRUE(SameBits(g.omegad, r.gains.omegad)) << name;
    }
  }
}

TEST(TuneResultsWriter, BestConfigRunsTheBestGains) {
  const Tuned t = TuneShortConfig();
  const nlohmann::ordered_json doc = TuneResultsToJson(t.results, t.config, "tune.json");
  const TunedVariant* best = t.results.best();
  ASSERT_NE(best, nullptr);
  EXPECT_EQ(doc["best"]["observer"], best->variant.name());
  EXPECT_EQ(doc["best"]["cost"].get<double>(), best->cost.value);

  const LoadedConfig run = LoadConfigText(doc["best_config"].dump(), "best_config", ".");
  const AdrcOptions& adrc = run.scenario.controller.adrc;
  EXPECT_EQ(adrc.observer, best->variant);
  EXPECT_TRUE(SameBits(adrc.omega0, best->gains.omega0));
  EXPECT_TRUE(SameBits(adrc.omegac, best->gains.omegac));
  if (best->has_omegad) {
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(adrc.omegad[c], std::vector<double>{best->gains.omegad[c]});
  }
  // The rest is the base config.
  EXPECT_EQ(run.scenario.sim.T, t.config.base.scenario.sim.T);
  EXPECT_FALSE(doc["best_config"].contains("tune"));
}

TEST(TuneResultsWriter, ScenarioSetHasOneNamedBreakdownEach) {
  const Tuned t = TuneShortConfig();
  const nlohmann::ordered_json doc = TuneResultsToJson(t.results, t.config, "tune.json");
  EXPECT_EQ(doc["config"], "tune.json");
  EXPECT_EQ(doc["kind"], kTuneResultsKind);
  EXPECT_EQ(doc["version"], kTuneResultsVersion);
  EXPECT_EQ(doc["interrupted"], t.results.interrupted);
  ASSERT_EQ(doc["variants"].size(), t.results.variants.size());
  for (std::size_t v = 0; v < t.results.variants.size(); ++v) {
    const TunedVariant& r = t.results.variants[v];
    const auto& j = doc["variants"][v];
    EXPECT_EQ(j["observer"], r.variant.name());
    EXPECT_EQ(j["cost"].get<double>(), r.cost.value);
    EXPECT_EQ(j["default_cost"].get<double>(), r.baseline_cost);
    EXPECT_EQ(j["evaluations"].get<long>(), r.search.evaluations);
    EXPECT_EQ(j["status"], TuneStatusName(r.search.status));
    ASSERT_TRUE(j["breakdown"].is_array());
    ASSERT_EQ(j["breakdown"].size(), t.config.scenario_names.size());
    for (std::size_t i = 0; i < t.config.scenario_names.size(); ++i) {
      EXPECT_EQ(j["breakdown"][i]["name"], t.config.scenario_names[i]);
      EXPECT_EQ(j["breakdown"][i]["breakdown"]["total"].get<double>(), r.cost.scenarios[i].total);
    }
  }
  // The text written is the document, indented by 2, with a final newline.
  std::ostringstream text;
  WriteTuneResults(text, t.results, t.config, "tune.json");
  EXPECT_EQ(text.str(), doc.dump(2) + "\n");
}

TEST(TuneResultsWriter, NothingTunedHasNoBest) {
  const Tuned t = TuneShortConfig();
  const nlohmann::ordered_json doc = TuneResultsToJson(TuneVariantsSummary{}, t.config, "x.json");
  EXPECT_TRUE(doc["variants"].empty());
  EXPECT_FALSE(doc.contains("best"));
  EXPECT_FALSE(doc.contains("best_config"));
}

}  // namespace
}  // namespace usvtune
