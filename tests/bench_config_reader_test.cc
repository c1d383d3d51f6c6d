// The bench config reader (io/bench/bench_config_reader.h): how scenarios,
// variants, tuned gains and the studies become runs, and the shipped
// configs/bench_paper.json. Nothing is simulated here.
#include "io/bench/bench_config_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/json_path.h"
#include "io/tuning/tuned_gains_reader.h"
#include "testing/temp_dir.h"

namespace usvtune {
namespace {

const std::string kBase = R"({"vessel": {"preset": "paper", "plant_scale": 1.2},
  "reference": {"type": "paper"},
  "controller": {"type": "adrc", "observer": "HESO", "omega0": 10, "omegac": 2, "omegad": 1},
  "sim": {"T": 2, "Ts": 0.01}})";

BenchConfig Load(const std::string& rest, const TunedGains* tuned = nullptr) {
  return LoadBenchConfigText("{\"base\": " + kBase + ", " + rest + "}", "b.json", ".", {}, tuned);
}

TEST(BenchConfigReader, ScenariosTimesVariantsInOrder) {
  const BenchConfig c = Load(R"("variants": ["GESO", "LESO"],
    "scenarios": [{"name": "a"}, {"name": "b", "config": {"sim": {"Ts": 0.005}},
                                  "set": ["controller.omegac=3"], "variants": ["NHESO"]}])");
  ASSERT_EQ(c.runs.size(), 3u);
  ASSERT_EQ(c.scenarios.size(), 2u);
  EXPECT_EQ(c.scenarios[0].variants, (std::vector<std::string>{"GESO", "LESO"}));
  EXPECT_EQ(c.scenarios[1].first_run, 2u);
  EXPECT_EQ(c.runs[0].config.controller.adrc.observer, ObserverKind::kGeso);
  EXPECT_EQ(c.runs[1].config.controller.adrc.observer, ObserverKind::kLeso);
  const BenchRun& b = c.runs[2];
  EXPECT_EQ(b.scenario, "b");
  EXPECT_EQ(b.config.controller.adrc.observer, ObserverKind::kNheso);
  EXPECT_EQ(b.config.sim.Ts, 0.005);                   // merged over the base
  EXPECT_EQ(b.config.sim.T, 2.0);                      // kept from the base
  EXPECT_EQ(b.config.controller.adrc.omegac[1], 3.0);  // set
  EXPECT_EQ(b.steady_start, 1.0);                      // T / 2
  EXPECT_TRUE(b.log);
}

TEST(BenchConfigReader, DefaultVariantsAreTheSixInTableOrder) {
  const BenchConfig c = Load(R"("scenarios": [{"name": "a"}])");
  EXPECT_EQ(c.scenarios[0].variants,
            (std::vector<std::string>{"LESO", "GESO", "HESO", "NLESO", "NGESO", "NHESO"}));
}

TEST(BenchConfigReader, CustomVariantMergesItsController) {
  const BenchConfig c = Load(R"("variants": [{"name": "HESO[1+2]",
      "controller": {"observer": "HESO", "omegad": [1, 2], "omega0": 15}}],
    "scenarios": [{"name": "a"}])");
  const AdrcOptions& a = c.runs[0].config.controller.adrc;
  EXPECT_EQ(c.runs[0].variant, "HESO[1+2]");
  EXPECT_EQ(a.omegad[2], (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(a.omega0[0], 15.0);
  EXPECT_EQ(a.omegac[0], 2.0);
}

TEST(BenchConfigReader, PidVariantRunsAPidWithTheScenariosActuation) {
  const BenchConfig c = Load(R"("variants": ["LESO", "PID",
      {"name": "PIDslow", "controller": {"type": "pid", "omegac": 1, "omegaf": 30}}],
    "scenarios": [{"name": "a", "config": {"controller": {"tau_max": [20, 20, 5]}}}],
    "studies": {"omega0_sweep": {"scenario": "a", "omega0": [5, 10]}})");
  ASSERT_EQ(c.scenarios[0].variants, (std::vector<std::string>{"LESO", "PID", "PIDslow"}));
  const ControllerOptions& pid = c.runs[1].config.controller;
  EXPECT_EQ(pid.type, ControllerOptions::Type::kPid);
  EXPECT_EQ(pid.pid.omegac, (std::array<double, 3>{2, 2, 2}));  // PidOptions defaults
  EXPECT_EQ(*pid.tau_max, Eigen::Vector3d(20, 20, 5));
  const ControllerOptions& slow = c.runs[2].config.controller;
  EXPECT_EQ(slow.type, ControllerOptions::Type::kPid);
  EXPECT_EQ(slow.pid.omegac[1], 1.0);
  EXPECT_EQ(slow.pid.omegaf[1], 30.0);
  // The ω0 sweep varies the observer: only LESO is swept.
  ASSERT_EQ(c.omega0_sweep.size(), 2u);
  EXPECT_EQ(c.omega0_sweep[0].variant, "LESO");
  // With tuned gains the PID takes the file's PID entry; the observers theirs.
  const TunedGains tuned = ReadTunedGainsText(R"({"variants": [
      {"observer": "LESO", "gains": {"omega0": [20, 20, 20], "omegac": [1, 1, 1]}},
      {"observer": "PID", "gains": {"omegac": [3, 3, 3], "omegaf": [70, 70, 70]}}]})",
                                              "t.json");
  const BenchConfig t =
      Load(R"("variants": ["LESO", "PID"], "scenarios": [{"name": "a"}])", &tuned);
  EXPECT_EQ(t.runs[1].config.controller.pid.omegac[0], 3.0);
  EXPECT_EQ(t.runs[1].config.controller.pid.omegaf[0], 70.0);
  EXPECT_EQ(t.runs[0].config.controller.adrc.omega0[0], 20.0);
}

TEST(BenchConfigReader, PidInAnObserverStudyIsRefused) {
  try {
    Load(R"("variants": ["LESO", "PID"], "scenarios": [{"name": "a"}],
      "studies": {"omega0_sweep": {"scenario": "a", "omega0": [5], "variants": ["PID"]}})");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: studies.omega0_sweep.variants[0]"),
              std::string::npos)
        << e.what();
  }
}

TEST(BenchConfigReader, TunedGainsReplaceTheSharedOnesButNotAVariantsOwn) {
  const TunedGains tuned = ReadTunedGainsText(R"({"variants": [
      {"observer": "HESO", "gains": {"omega0": [30, 31, 32], "omegac": [1, 1, 1],
                                     "omegad": [0.5, 0.5, 0.5]}}]})",
                                              "t.json");
  const BenchConfig c = Load(R"("variants": ["HESO", {"name": "H2",
      "controller": {"observer": "HESO", "omegad": [1, 2]}}], "scenarios": [{"name": "a"}])",
                             &tuned);
  EXPECT_EQ(c.gains, "t.json");
  const AdrcOptions& h = c.runs[0].config.controller.adrc;
  EXPECT_EQ(h.omega0, (std::array<double, 3>{30, 31, 32}));
  EXPECT_EQ(h.omegad[0], (std::vector<double>{0.5}));
  const AdrcOptions& h2 = c.runs[1].config.controller.adrc;
  EXPECT_EQ(h2.omega0[2], 32.0);                             // tuned
  EXPECT_EQ(h2.omegad[0], (std::vector<double>{1.0, 2.0}));  // its own
  EXPECT_THROW(Load(R"("variants": ["LESO"], "scenarios": [{"name": "a"}])", &tuned), ConfigError);
}

TEST(BenchConfigReader, StudiesBecomeRunsAfterTheMainMatrix) {
  const BenchConfig c = Load(R"("variants": ["LESO", "HESO"], "scenarios": [{"name": "a"}],
    "studies": {
      "harmonic": {"scenarios": ["a"], "variants": [
          {"name": "H2", "controller": {"observer": "HESO", "omegad": [1, 2]}}, "HESO"]},
      "omega0_sweep": {"scenario": "a", "omega0": [5, 20]},
      "discretization": {"scenario": "a", "Ts": [0.001, 0.05], "forms": ["predictive"],
                         "variants": ["GESO"]}})");
  // Main: LESO, HESO and the harmonic study's H2 (HESO is there already).
  EXPECT_EQ(c.scenarios[0].variants, (std::vector<std::string>{"LESO", "HESO", "H2"}));
  EXPECT_EQ(c.harmonic_variants, (std::vector<std::string>{"H2", "HESO"}));
  ASSERT_EQ(c.omega0_sweep.size(), 4u);
  ASSERT_EQ(c.discretization.size(), 2u);
  ASSERT_EQ(c.runs.size(), 3u + 4u + 2u);
  for (const Omega0SweepPoint& p : c.omega0_sweep) {
    EXPECT_GE(p.run, 3u);
    EXPECT_FALSE(c.runs[p.run].log);
    EXPECT_EQ(c.runs[p.run].config.controller.adrc.omega0[1], p.omega0);
    EXPECT_EQ(c.runs[p.run].variant, p.variant);
  }
  EXPECT_EQ(c.omega0_sweep[1].variant, "LESO");
  EXPECT_EQ(c.omega0_sweep[1].omega0, 20.0);
  const BenchRun& d = c.runs[c.discretization[1].run];
  EXPECT_EQ(d.config.sim.Ts, 0.05);
  EXPECT_EQ(d.config.controller.adrc.form, ObserverForm::kPredictive);
  EXPECT_EQ(d.config.controller.adrc.observer, ObserverKind::kGeso);
}

// "logs": which runs keep a per-step log. The figures draw the main matrix
// only, so "drawn" (the default) is exactly the main runs.
TEST(BenchConfigReader, LogsModeSelectsWhichRunsLog) {
  const std::string rest = R"("variants": ["LESO", "HESO"], "scenarios": [{"name": "a"}],
    "studies": {"omega0_sweep": {"scenario": "a", "omega0": [5]},
                "discretization": {"scenario": "a", "Ts": [0.001], "variants": ["GESO"]}})";
  const auto logged = [](const BenchConfig& c) {
    std::vector<bool> v;
    for (const BenchRun& r : c.runs) v.push_back(r.log);
    return v;
  };
  // 2 main runs, 2 sweep runs, 2 discretization runs (both forms).
  const BenchConfig drawn = Load(rest);
  EXPECT_EQ(drawn.logs, BenchLogs::kDrawn);
  EXPECT_EQ(logged(drawn), (std::vector<bool>{true, true, false, false, false, false}));
  EXPECT_EQ(logged(Load(rest + R"(, "logs": "drawn")")), logged(drawn));
  const BenchConfig all = Load(rest + R"(, "logs": "all")");
  EXPECT_EQ(all.logs, BenchLogs::kAll);
  EXPECT_EQ(logged(all), std::vector<bool>(6, true));
  const BenchConfig none = Load(rest + R"(, "logs": "none")");
  EXPECT_EQ(none.logs, BenchLogs::kNone);
  EXPECT_EQ(logged(none), std::vector<bool>(6, false));
  try {
    Load(rest + R"(, "logs": "drwan")");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "b.json: logs: \"drwan\" is not one of all, drawn, none; did you mean \"drawn\"?");
  }
  EXPECT_THROW(Load(rest + R"(, "logs": true)"), ConfigError);
}

TEST(BenchConfigReader, ErrorsNameTheFileAndThePlace) {
  const auto message = [](const std::string& rest) {
    try {
      Load(rest);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"("scenarios": [{"name": "a"}, {"name": "a"}])"),
            "b.json: scenarios[1].name: \"a\" is used twice");
  EXPECT_EQ(message(R"("scenarios": [])"), "b.json: scenarios: needs at least one scenario");
  EXPECT_EQ(message(R"("scenarios": [{"name": "a"}], "studys": {})"),
            "b.json: unknown key \"studys\" at top level; did you mean \"studies\"?");
  EXPECT_EQ(message(R"("scenarios": [{"name": "a"}],
                       "studies": {"discretization": {"scenario": "a", "Ts": [0.03]}})"),
            "b.json: scenario \"a\", variant \"LESO\" (discretization at current, Ts = 0.03): "
            "sim.T: 2 must be a whole number of periods sim.Ts = 0.03");
}

// A file name resolves against the folder of the file it is written in,
// and against the working directory when --set wrote it.
TEST(BenchConfigReader, FileNamesResolveWhereTheyWereWritten) {
  namespace fs = std::filesystem;
  const testing::TempDir scratch("usvtune-bench-anchors-");
  const fs::path& dir = scratch.path();
  ASSERT_FALSE(dir.empty()) << "no temporary directory";
  fs::create_directories(dir / "sub");
  const std::string hull = R"({"params": {"m11": 25}})";
  std::ofstream(dir / "sub" / "hull.json") << hull;
  std::ofstream(dir / "hull2.json") << hull;
  std::ofstream(dir / "sub" / "base.json")
      << R"({"vessel": {"preset": "paper", "params_file": "hull.json"}, "sim": {"T": 2}})";
  std::ofstream(dir / "bench.json") << R"({"base": "sub/base.json", "variants": ["LESO"],
      "scenarios": [{"name": "a"}, {"name": "b", "set": ["vessel.params_file=hull2.json"]}]})";
  auto has = [](const BenchConfig& c, const fs::path& file) {
    return std::any_of(c.inputs.begin(), c.inputs.end(),
                       [&](const auto& in) { return in.path == file.string(); });
  };
  // The base's hull beside the base; the scenario set's beside the bench file.
  const BenchConfig c = LoadBenchConfigFile((dir / "bench.json").string(), {}, nullptr);
  EXPECT_TRUE(has(c, dir / "sub" / "hull.json"));
  EXPECT_TRUE(has(c, dir / "hull2.json"));
  EXPECT_EQ(c.runs[0].config.nominal.m11, 25.0);

  // --set base=… was typed in the shell: relative to the working directory.
  const fs::path old_cwd = fs::current_path();
  fs::current_path(dir / "sub");
  const BenchConfig d = LoadBenchConfigFile((dir / "bench.json").string(),
                                            std::vector<std::string>{"base=base.json"}, nullptr);
  fs::current_path(old_cwd);
  EXPECT_TRUE(has(d, dir / "sub" / "base.json"));
  // From elsewhere the same text names no file, although it would relative
  // to the bench file.
  EXPECT_THROW(LoadBenchConfigFile((dir / "bench.json").string(),
                                   std::vector<std::string>{"base=sub/base.json"}, nullptr),
               ConfigError);
}

TEST(BenchConfigReader, ShippedBenchPaperConfig) {
  const BenchConfig c =
      LoadBenchConfigFile(std::string(USVTUNE_SOURCE_DIR) + "/configs/bench_paper.json");
  std::vector<std::string> names;
  for (const BenchScenarioInfo& s : c.scenarios) names.push_back(s.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"paper", "paper_noise", "waves", "wind_waves", "saturated"}));
  for (const BenchScenarioInfo& s : c.scenarios) {
    SCOPED_TRACE(s.name);
    const BenchRun& r = c.runs[s.first_run];
    EXPECT_GE(s.variants.size(), 6u);
    EXPECT_EQ(r.config.sim.T, 100.0);
    EXPECT_EQ(s.steady_start, 50.0);
  }
  EXPECT_EQ(c.runs[c.scenarios[1].first_run].config.noise.std, Eigen::Vector3d(0.01, 0.01, 0.001));
  EXPECT_TRUE(c.runs[c.scenarios[4].first_run].config.controller.tau_max.has_value());
  EXPECT_EQ(c.harmonic_scenarios, (std::vector<std::string>{"paper", "waves"}));
  // The PID baseline is in every scenario of the main matrix, with its
  // configured gains and the scenario's limits, and in no study.
  for (const BenchScenarioInfo& s : c.scenarios) {
    SCOPED_TRACE(s.name);
    const auto it = std::find(s.variants.begin(), s.variants.end(), "PID");
    ASSERT_NE(it, s.variants.end());
    const ControllerOptions& pid =
        c.runs[s.first_run + (it - s.variants.begin())].config.controller;
    EXPECT_EQ(pid.type, ControllerOptions::Type::kPid);
    EXPECT_EQ(pid.pid.omegac[0], 2.0);
    EXPECT_EQ(pid.pid.omegaf[2], 50.0);
    EXPECT_EQ(pid.tau_max.has_value(), c.runs[s.first_run].config.controller.tau_max.has_value());
  }
  for (const Omega0SweepPoint& p : c.omega0_sweep) EXPECT_NE(p.variant, "PID");
  for (const DiscretizationPoint& p : c.discretization) EXPECT_NE(p.variant, "PID");
  EXPECT_FALSE(c.omega0_sweep.empty());
  std::vector<double> ts;
  for (const DiscretizationPoint& p : c.discretization)
    if (std::find(ts.begin(), ts.end(), p.Ts) == ts.end()) ts.push_back(p.Ts);
  for (double want : {0.001, 0.01, 0.05})
    EXPECT_NE(std::find(ts.begin(), ts.end(), want), ts.end()) << want;
}

}  // namespace
}  // namespace usvtune
