// The PID baseline as a tune variant (equations.md §12, §15): its gain
// space (log10 ωc, log10 ωf), the bound flags that name ωf, a short tune
// that lowers the cost below its start and whose best_config, read back
// as a config, reproduces the tuned run, the loop margins of the PID (not
// of the config's ADRC), and the gains file that carries it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "analysis/loop_analysis.h"
#include "core/sim/cost.h"
#include "core/sim/run_metrics.h"
#include "core/sim/simulator.h"
#include "io/config_reader.h"
#include "io/tuning/tune_config_reader.h"
#include "io/tuning/tune_results_writer.h"
#include "io/tuning/tuned_gains_reader.h"
#include "optimizers/tuning/bound_flags.h"
#include "optimizers/tuning/gain_space.h"
#include "optimizers/tuning/tune_variants.h"
#include "testing/test_util.h"

namespace usvtune {
namespace {

const ControllerVariant kPid = ControllerVariant::Pid();

bool SameBits(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(a)) == 0;
}

TEST(PidGainSpace, IsLogOmegacAndLogOmegafInTheirBounds) {
  GainSpaceOptions o;
  const GainSpace shared(kPid, o);
  ASSERT_EQ(shared.dimension(), 2);
  EXPECT_FALSE(shared.has_omegad());
  EXPECT_EQ(shared.lower(), (std::vector<double>{std::log10(0.1), std::log10(1.0)}));
  EXPECT_EQ(shared.upper(), (std::vector<double>{std::log10(10.0), std::log10(1000.0)}));
  o.per_channel = true;
  o.omegaf = {5.0, 200.0};
  const GainSpace per(kPid, o);
  ASSERT_EQ(per.dimension(), 6);
  EXPECT_EQ(per.upper()[5], std::log10(200.0));  // ωf of ψ
  EXPECT_EQ(per.lower()[4], std::log10(0.1));    // ωc of ψ
}

TEST(PidGainSpace, EncodeDecodeRoundTripsAndClampsIntoTheBox) {
  GainSpaceOptions o;
  o.per_channel = true;
  const GainSpace space(kPid, o);
  Gains g;
  g.omegac = {0.37, 2.0, 9.5};
  g.omegaf = {1.5, 50.0, 999.0};
  const Gains back = space.Decode(space.Encode(g));
  // 10^(log10 x) loses at most a few ulp of x: 1e-14 relative is ~50 ulp.
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(back.omegac[c], g.omegac[c], 1e-14 * g.omegac[c]) << c;
    EXPECT_NEAR(back.omegaf[c], g.omegaf[c], 1e-14 * g.omegaf[c]) << c;
  }
  g.omegac = {0.01, 2.0, 50.0};  // below and above [0.1, 10]
  g.omegaf = {0.5, 50.0, 5000.0};
  const std::vector<double> x = space.Encode(g);
  EXPECT_EQ(x[0], std::log10(0.1));
  EXPECT_EQ(x[1], 0.0);  // log10 1
  EXPECT_EQ(x[4], 1.0);  // log10 10
  EXPECT_EQ(x[5], 3.0);  // log10 1000
}

TEST(PidGainSpace, ApplyMakesAPidByBandwidthAndKeepsTheActuation) {
  Scenario s;
  s.controller.tau_max = Eigen::Vector3d(20, 20, 5);
  s.controller.pid.gains = PidOptions::Explicit{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  s.controller.pid.tt = std::array<double, 3>{1, 1, 1};
  Gains g;
  g.omegac = {1.0, 2.0, 3.0};
  g.omegaf = {40.0, 50.0, 60.0};
  GainSpace(kPid, GainSpaceOptions{}).Apply(g, &s);
  EXPECT_EQ(s.controller.type, ControllerOptions::Type::kPid);
  EXPECT_FALSE(s.controller.pid.gains);
  EXPECT_FALSE(s.controller.pid.tt);
  EXPECT_EQ(s.controller.pid.omegac, g.omegac);
  EXPECT_EQ(s.controller.pid.omegaf, g.omegaf);
  EXPECT_EQ(*s.controller.tau_max, Eigen::Vector3d(20, 20, 5));
  // (15.4) at ωc = 2: Kp = 3ωc², Ki = ωc³, Kd = 3ωc.
  const PidGains y = s.controller.pid.ChannelGains(1);
  EXPECT_DOUBLE_EQ(y.kp, 12.0);
  EXPECT_DOUBLE_EQ(y.ki, 8.0);
  EXPECT_DOUBLE_EQ(y.kd, 6.0);
  // And an observer variant makes it an ADRC controller again.
  GainSpace(ObserverKind::kLeso, GainSpaceOptions{}).Apply(Gains{{5, 5, 5}, {1, 1, 1}, {}, {}}, &s);
  EXPECT_EQ(s.controller.type, ControllerOptions::Type::kAdrc);
}

TEST(PidBoundFlags, NameOmegafAndItsBoundsKey) {
  GainSpaceOptions o;
  o.per_channel = true;
  const GainSpace space(kPid, o);
  std::vector<double> x = {0.3, 1.5, 0.3, 3.0, 0.3, 1.5};  // ωf of y at 1000
  const std::vector<BoundHit> hits = FindBoundHits(space, x);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].Label(), "omegaf.y (upper)");
  EXPECT_EQ(hits[0].Warning(),
            "omegaf.y = 1000 is on its upper search bound [1, 1000]; widen tune.bounds.omegaf");
}

// Short enough for a test, long enough that the gains matter: 8 s of the
// paper scenario (Ts = 0.01) from a PID at ωc = 2, ωf = 100.
constexpr const char* kConfig = R"({
  "vessel": {"preset": "paper", "plant_scale": 1.2},
  "disturbance": [{"type": "bias", "value": [1, 1, 0.5]}],
  "reference": {"type": "paper"},
  "controller": {"type": "pid", "omegac": 2, "omegaf": 100, "tau_max": [40, 40, 10]},
  "sim": {"T": 8},
  "tune": {
    "variants": ["PID"],
    "criterion": "ITAE",
    "global": {"evaluations": 30},
    "local": {"evaluations": 20}
  }
})";

struct Tuned {
  TuneConfig config;
  TuneVariantsSummary results;
};

Tuned TunePid() {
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
  t.results = TuneVariants(set, t.config.base.scenario.controller, o);
  return t;
}

TEST(PidTune, LowersTheCostBelowItsStartAndItsBestConfigReproducesIt) {
  const Tuned t = TunePid();
  ASSERT_EQ(t.results.variants.size(), 1u);
  const TunedVariant& r = t.results.variants[0];
  EXPECT_TRUE(r.variant.is_pid());
  // The start is the config's PID (ωc = 2, ωf = 100), evaluated first.
  ASSERT_FALSE(r.search.history.empty());
  EXPECT_EQ(r.search.history.front().first, 1);
  EXPECT_EQ(r.search.history.front().second, r.baseline_cost);
  ASSERT_TRUE(r.cost.all_stable());
  EXPECT_LT(r.cost.value, r.baseline_cost);

  // best_config is a "pid" config by bandwidth with the tuned gains.
  const nlohmann::json best = BestConfig(r, t.config);
  EXPECT_EQ(best["controller"]["type"], "pid");
  const LoadedConfig run = LoadConfigText(best.dump(), "best_config", ".");
  ASSERT_EQ(run.scenario.controller.type, ControllerOptions::Type::kPid);
  EXPECT_TRUE(SameBits(run.scenario.controller.pid.omegac, r.gains.omegac));
  EXPECT_TRUE(SameBits(run.scenario.controller.pid.omegaf, r.gains.omegaf));
  EXPECT_EQ(*run.scenario.controller.tau_max, Eigen::Vector3d(40, 40, 10));
  // The same scenario, the same deterministic run: the cost and the
  // metrics agree to the bit.
  EXPECT_EQ(EvaluateCost(run.scenario, t.config.cost).total, r.cost.scenarios[0].total);
  const RunSummary m = Summarize(Simulator(run.scenario), run.steady_start);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(m.channel[c].max_steady_error, r.metrics.channel[c].max_steady_error) << c;
    EXPECT_EQ(m.channel[c].rms_error, r.metrics.channel[c].rms_error) << c;
    EXPECT_EQ(m.channel[c].effort, r.metrics.channel[c].effort) << c;
  }
}

TEST(PidTune, ReportsThePidsLoopMargins) {
  const Tuned t = TunePid();
  const TunedVariant& r = t.results.variants[0];
  const Scenario& s = t.config.base.scenario;
  for (int c = 0; c < 3; ++c) {
    const LoopMargins m =
        AnalyzePidChannelLoop(PidGains::FromBandwidth(r.gains.omegac[c], r.gains.omegaf[c]),
                              s.nominal[c] / s.plant[c], s.sim.Ts);
    EXPECT_TRUE(r.margins[c].closed_loop_stable) << c;
    EXPECT_EQ(r.margins[c].phase_margin_deg, m.phase_margin_deg) << c;
    EXPECT_EQ(r.margins[c].gain_margin_db, m.gain_margin_db) << c;
    EXPECT_EQ(r.margins[c].delay_margin_s, m.delay_margin_s) << c;
  }
}

TEST(PidTune, ResultsFileCarriesThePidGainsBitForBit) {
  Tuned t = TunePid();
  t.results.variants[0].gains.omegaf = {1.0 / 3.0, std::nextafter(50.0, 60.0), 0.1 + 0.2};
  const nlohmann::ordered_json doc = TuneResultsToJson(t.results, t.config, "tune.json");
  const auto& gains = doc["variants"][0]["gains"];
  EXPECT_EQ(doc["variants"][0]["observer"], "PID");
  EXPECT_FALSE(gains.contains("omega0"));
  EXPECT_TRUE(gains.contains("omegaf"));
  const TunedGains read = ReadTunedGainsText(doc.dump(2), "tuned.json");
  ASSERT_EQ(read.by_variant.count(kPid), 1u);
  EXPECT_TRUE(SameBits(read.by_variant.at(kPid).omegac, t.results.variants[0].gains.omegac));
  EXPECT_TRUE(SameBits(read.by_variant.at(kPid).omegaf, t.results.variants[0].gains.omegaf));
  EXPECT_EQ(doc["tune"]["bounds"]["omegaf"], nlohmann::ordered_json::array({1.0, 1000.0}));
}

std::string ErrorFrom(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PidTuneConfig, VariantsAndBoundsAreReadAndChecked) {
  EXPECT_EQ(ParseVariantList("LESO,PID"),
            (std::vector<ControllerVariant>{ObserverKind::kLeso, kPid}));
  EXPECT_EQ(ErrorFrom([] { ParseVariantList("PID,LESO,PID"); }),
            "--variants: \"PID\" is listed twice in \"PID,LESO,PID\"");
  const auto load = [](const std::string& tune) {
    return ErrorFrom([&] {
      LoadTuneConfigText(R"({"controller": {"omega0": 10}, "tune": )" + tune + "}", "t.json", ".");
    });
  };
  EXPECT_EQ(load(R"({"variants": ["PID"], "bounds": {"omegaf": [100, 10]}})"),
            "t.json: tune.bounds.omegaf: [100, 10]: lower bound must be < upper bound");
  EXPECT_NE(load(R"({"bounds": {"omegaf": [0, 10]}})").find("t.json: tune.bounds.omegaf[0]"),
            std::string::npos);
  EXPECT_EQ(load(R"({"variants": ["PID", "PID"]})"),
            "t.json: tune.variants[1]: \"PID\" is listed twice (also [0])");
  EXPECT_EQ(load(R"({"variants": ["LESO", "PID"]})"), "(no error)");
}

TEST(PidTunedGains, APidEntryNeedsOmegacAndOmegaf) {
  const std::string e = ErrorFrom([] {
    ReadTunedGainsText(R"({"variants": [{"observer": "PID", "gains": {"omegac": 2}}]})", "g.json");
  });
  EXPECT_NE(e.find("g.json: variants[0].gains"), std::string::npos) << e;
  EXPECT_NE(e.find("omegaf"), std::string::npos) << e;
}

}  // namespace
}  // namespace usvtune
