// `usvtune verify` through the real binary: the output directory, its
// independence of the thread count, worst_draw.json rerun by `simulate -c`
// to the same figures, tuned gains, and the config errors that exit 2
// writing nothing. Runs are short (T = 4 s, 20 draws).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs";

// The paper scenario, shortened and started on the reference, with noise,
// force limits and every kind of uncertainty the paper case has.
json Config() {
  return json::parse(R"({
  "vessel": {"preset": "paper", "plant_scale": 1.2},
  "disturbance": [
    {"type": "sinusoid", "amplitude": [3, 3, 1], "omega": 1, "phase": [0, -1.0471975511965976, 0]},
    {"type": "bias", "value": [0, 0, 3]}
  ],
  "noise": {"std": [0.01, 0.01, 0.001], "seed": 1},
  "reference": {"type": "paper"},
  "controller": {"type": "adrc", "observer": "HESO", "omega0": 10, "omegac": 2, "omegad": 1,
                 "tau_max": [20, 20, 5]},
  "sim": {"T": 4, "Ts": 0.01, "steady_start": 2,
          "initial_state": [0, 10, 0.09999833334166665, 0.5, 0, 0]},
  "uncertainty": {
    "samples": 50, "seed": 4, "hull": "hull.json",
    "plant_scale": {"type": "uniform", "range": [0.5, 1.5]},
    "disturbance_amplitude": {"type": "normal", "mean": 1, "std": 0.2},
    "disturbance_frequency": {"type": "uniform", "range": [0.8, 1.2]},
    "noise_level": {"type": "uniform", "range": [0.5, 2]},
    "b0": {"type": "normal", "mean": 1, "std": 0.1}
  }
})");
}

class CliVerify : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    WriteWork("verify.json", Config().dump(2));
    WriteWork("hull.json", Slurp(kConfigs + "/hull_paper.json"));
  }
};

TEST_F(CliVerify, WritesTheDirectory) {
  const Result r = RunLine("verify --config verify.json --samples 20 --out out --no-plots");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("P(stable) = "), std::string::npos);
  for (const char* f : {"verify.json", "runs.csv", "report.md", "worst_draw.json"})
    EXPECT_TRUE(fs::is_regular_file(Work(std::string("out/") + f))) << f;
  const json v = json::parse(Slurp(Work("out/verify.json")));
  EXPECT_EQ(v["samples"], 20);
  EXPECT_EQ(v["runs"].size(), 20u);
  const long stable = v["p_stable"]["stable"];
  EXPECT_EQ(stable + v["p_stable"]["unstable"].get<long>(), 20);
  EXPECT_LE(v["p_stable"]["lower95"].get<double>(), v["p_stable"]["estimate"].get<double>());
  std::istringstream csv(Slurp(Work("out/runs.csv")));
  std::string line;
  long rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 20);  // one row per run under the header
  EXPECT_EQ(testing::CliTest::Temporaries(Work("out")).size(), 0u);
}

TEST_F(CliVerify, ResultsDoNotDependOnTheThreadCount) {
  ASSERT_EQ(
      RunLine("verify -c verify.json --samples 20 --out one --threads 1 --no-plots -q").status, 0);
  ASSERT_EQ(
      RunLine("verify -c verify.json --samples 20 --out two --threads 2 --no-plots -q").status, 0);
  EXPECT_EQ(Slurp(Work("one/verify.json")), Slurp(Work("two/verify.json")));
  EXPECT_EQ(Slurp(Work("one/runs.csv")), Slurp(Work("two/runs.csv")));
}

TEST_F(CliVerify, WorstDrawRerunsToTheSameFigures) {
  ASSERT_EQ(RunLine("verify -c verify.json --samples 20 --out out --no-plots -q").status, 0);
  const json v = json::parse(Slurp(Work("out/verify.json")));
  const json& worst = v["runs"][v["worst"]["run"].get<std::size_t>()];
  const Result s = RunLine("simulate -c out/worst_draw.json --summary s.json --quiet");
  ASSERT_EQ(s.status, 0) << s.err;
  const json summary = json::parse(Slurp(Work("s.json")));
  // The plant is written as params × plant_scale: equal to a few ulp, and
  // a stable run carries an ulp through as about as much.
  for (const char* ch : {"x", "y", "psi"}) {
    const double want = worst[std::string("max_steady_error_") + ch];
    EXPECT_NEAR(summary["channels"][ch]["max_steady_error"].get<double>(), want, 1e-9 * want) << ch;
    const double rms = worst[std::string("rms_error_") + ch];
    EXPECT_NEAR(summary["channels"][ch]["rms_error"].get<double>(), rms, 1e-9 * rms) << ch;
  }
}

TEST_F(CliVerify, TunedGainsOfTheChosenVariant) {
  WriteWork("tuned.json", R"({"variants": [
    {"observer": "LESO", "gains": {"omega0": [20, 20, 20], "omegac": [1.5, 1.5, 1.5]}}]})");
  ASSERT_EQ(RunLine("verify -c verify.json --gains tuned.json --variant LESO --samples 3 --out out "
                    "--no-plots -q")
                .status,
            0);
  const json v = json::parse(Slurp(Work("out/verify.json")));
  EXPECT_EQ(v["scenario"]["controller"]["observer"], "LESO");
  EXPECT_EQ(v["scenario"]["controller"]["omega0"], json({20.0, 20.0, 20.0}));
  // Without --gains, the config's own controller.
  ASSERT_EQ(RunLine("verify -c verify.json --samples 3 --out own --no-plots -q").status, 0);
  const json own = json::parse(Slurp(Work("own/verify.json")));
  EXPECT_EQ(own["scenario"]["controller"]["observer"], "HESO");
  EXPECT_EQ(own["scenario"]["controller"]["omega0"], json({10.0, 10.0, 10.0}));
  // A variant the file does not hold is a config error.
  const Result r = RunLine("verify -c verify.json --gains tuned.json --variant HESO --out bad -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no tuned gains for HESO"), std::string::npos) << r.err;
}

// The PID baseline (equations.md §15): --variant PID makes the controller
// a pid one with the config's limits and takes the tuned PID entry; a
// config with a pid controller runs as it is; and a file holding only the
// PID, given for the config's ADRC observer, is a config error.
TEST_F(CliVerify, PidBaselineFromTunedGainsAndFromItsConfig) {
  WriteWork("tuned.json", R"({"variants": [
    {"observer": "PID", "gains": {"omegac": [1.5, 1.5, 1.5], "omegaf": [40, 40, 40]}}]})");
  ASSERT_EQ(RunLine("verify -c verify.json --gains tuned.json --variant PID --samples 3 --out out "
                    "--no-plots -q")
                .status,
            0);
  const json v = json::parse(Slurp(Work("out/verify.json")));
  EXPECT_EQ(v["scenario"]["controller"]["type"], "pid");
  EXPECT_EQ(v["scenario"]["controller"]["omegac"], json({1.5, 1.5, 1.5}));
  EXPECT_EQ(v["scenario"]["controller"]["omegaf"], json({40.0, 40.0, 40.0}));
  EXPECT_EQ(v["scenario"]["controller"]["tau_max"], json({20.0, 20.0, 5.0}));
  EXPECT_FALSE(v["scenario"]["controller"].contains("observer"));

  json pid = Config();
  pid["controller"] = {{"type", "pid"}, {"omegac", 2}, {"omegaf", 50}, {"tau_max", {20, 20, 5}}};
  WriteWork("verify_pid.json", pid.dump(2));
  const Result own = RunLine("verify -c verify_pid.json --samples 3 --out own --no-plots -q");
  ASSERT_EQ(own.status, 0) << own.err;
  const json o = json::parse(Slurp(Work("own/verify.json")));
  EXPECT_EQ(o["scenario"]["controller"]["type"], "pid");
  EXPECT_EQ(o["scenario"]["controller"]["omegaf"], json({50.0, 50.0, 50.0}));

  const Result r = RunLine("verify -c verify.json --gains tuned.json --out bad -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("tuned.json: no tuned gains for HESO; the file holds PID"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Work("bad")));
}

// The config's relative vessel.params_file is read from the config's
// directory with --gains too, not from the working directory.
TEST_F(CliVerify, TunedGainsOnAConfigWithARelativeParamsFile) {
  WriteWork("tuned.json", R"({"variants": [
    {"observer": "HESO", "gains": {"omega0": [8, 8, 8], "omegac": [1.5, 1.5, 1.5],
                                   "omegad": [1, 1, 1]}}]})");
  ASSERT_FALSE(fs::exists(Work("hull_paper.json")));
  const Result r = RunLine("verify -c " + kConfigs +
                           "/verify_paper.json --gains tuned.json --samples 2 --out out "
                           "--no-plots -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const json v = json::parse(Slurp(Work("out/verify.json")));
  EXPECT_EQ(v["scenario"]["controller"]["omega0"], json({8.0, 8.0, 8.0}));
  const json hull = json::parse(Slurp(kConfigs + "/hull_paper.json"));
  EXPECT_EQ(v["scenario"]["vessel"]["params"]["m11"], hull["params"]["m11"]);
}

TEST_F(CliVerify, FiguresWhenMatplotlibIsThere) {
  const Result r = RunLine("verify -c verify.json --samples 10 --out out -q");
  ASSERT_EQ(r.status, 0) << r.err;
  if (r.err.find("plotting unavailable") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_TRUE(fs::is_regular_file(Work("out/figures/max_steady_error_x.png")));
  EXPECT_TRUE(fs::is_regular_file(Work("out/figures/saturated_fraction.png")));
}

struct BadCase {
  const char* name;
  std::string path;  // JSON pointer into the config ("" = the hull file)
  json value;
  const char* message;
};

TEST_F(CliVerify, ConfigErrorsExit2AndWriteNothing) {
  json no_std = json::parse(Slurp(kConfigs + "/hull_paper.json"));
  no_std["std"]["m22"] = nullptr;  // what identify writes without covariance
  json no_corr = json::parse(Slurp(kConfigs + "/hull_paper.json"));
  no_corr.erase("correlation");
  json not_pd = json::parse(Slurp(kConfigs + "/hull_paper.json"));
  not_pd["correlation"]["matrix"][0][1] = 1.5;
  not_pd["correlation"]["matrix"][1][0] = 1.5;
  const std::vector<BadCase> cases = {
      {"lo > hi", "/uncertainty/plant_scale/range", {1.2, 0.8}, "lo must be <= hi"},
      {"unknown type", "/uncertainty/b0/type", "triangular", "uncertainty.b0.type"},
      {"N = 0", "/uncertainty/samples", 0, "uncertainty.samples"},
      {"N < 0", "/uncertainty/samples", -3, "uncertainty.samples"},
      {"N not an integer", "/uncertainty/samples", 2.5, "uncertainty.samples"},
      {"N huge", "/uncertainty/samples", 1000000000000LL, "uncertainty.samples"},
      {"negative std", "/uncertainty/disturbance_amplitude/std", -0.1, "std"},
      {"unknown key", "/uncertainty/plant_scael", json::object(), "plant_scael"},
      {"hull without std", "", no_std, "std.m22"},
      {"hull without correlation", "", no_corr, "correlation"},
      {"hull not positive definite", "", not_pd, "not positive definite"},
  };
  for (const BadCase& c : cases) {
    json config = Config();
    if (c.path.empty()) {
      WriteWork("bad_hull.json", c.value.dump());
      config["uncertainty"]["hull"] = "bad_hull.json";
    } else {
      config[json::json_pointer(c.path)] = c.value;
    }
    WriteWork("bad.json", config.dump());
    const std::vector<std::string> before = WorkFiles();
    const Result r = RunLine("verify -c bad.json --out out --no-plots");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("bad"), std::string::npos) << c.name << ": names the file: " << r.err;
    EXPECT_EQ(WorkFiles(), before) << c.name;
  }
  const Result r = RunLine("verify -c verify.json --samples 0 --out out");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("uncertainty.samples"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("out")));
}

TEST_F(CliVerify, ShippedConfigRuns) {
  const Result ok =
      RunLine("verify -c " + kConfigs + "/verify_paper.json --samples 4 --out out --no-plots -q");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const json v = json::parse(Slurp(Work("out/verify.json")));
  EXPECT_EQ(v["scenario"]["controller"]["tau_max"], json({20.0, 20.0, 5.0}));
  EXPECT_EQ(v["uncertainty"]["controller_model"], "nominal");
}

// The shipped identify → tune → verify configs: the nominal one is the
// robust one without tune.uncertainty, so their gains are comparable, and
// the verify draws have another seed than the tune's.
TEST_F(CliVerify, ShippedIdentifiedTuneConfigsRun) {
  json robust = json::parse(Slurp(kConfigs + "/tune_identified.json"));
  const json nominal = json::parse(Slurp(kConfigs + "/tune_identified_nominal.json"));
  EXPECT_NE(robust["tune"]["uncertainty"]["seed"], robust["uncertainty"]["seed"]);
  robust["tune"].erase("uncertainty");
  EXPECT_EQ(robust, nominal);
  const std::string shorten =
      " --variants LESO --set sim.T=2 --set tune.global.evaluations=2 --set "
      "tune.local.evaluations=0 --quiet";
  const Result t = RunLine("tune -c " + kConfigs + "/tune_identified.json --out tuned.json " +
                           shorten + " --set tune.uncertainty.samples=2");
  ASSERT_EQ(t.status, 0) << t.err;
  ASSERT_EQ(json::parse(Slurp(Work("tuned.json")))["variants"][0]["breakdown"].size(), 2u);
  const Result n =
      RunLine("tune -c " + kConfigs + "/tune_identified_nominal.json --out nominal.json" + shorten);
  ASSERT_EQ(n.status, 0) << n.err;
  const Result v = RunLine("verify -c " + kConfigs +
                           "/tune_identified.json --gains tuned.json --variant LESO --samples 2 "
                           "--out out --no-plots -q");
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(json::parse(Slurp(Work("out/verify.json")))["uncertainty"]["seed"], 2);
}

TEST_F(CliVerify, RefusesToReplaceADirectoryItDidNotWrite) {
  fs::create_directory(Work("keep"));
  WriteWork("keep/notes.txt", "mine");
  const Result r = RunLine("verify -c verify.json --samples 2 --out keep --no-plots");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no verify.json"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(Work("keep/notes.txt")), "mine");
  // A directory verify wrote is replaced whole.
  ASSERT_EQ(RunLine("verify -c verify.json --samples 2 --out out --no-plots -q").status, 0);
  WriteWork("out/stale.txt", "old");
  ASSERT_EQ(RunLine("verify -c verify.json --samples 3 --out out --no-plots -q").status, 0);
  EXPECT_FALSE(fs::exists(Work("out/stale.txt")));
  EXPECT_EQ(json::parse(Slurp(Work("out/verify.json")))["samples"], 3);
}

// tune.uncertainty: the robust set is the draws, named draw_0 … draw_N−1.
TEST_F(CliVerify, TuneDrawsItsRobustSetFromTheUncertainty) {
  json tune = Config();
  tune["tune"] = json::parse(R"({"variants": ["LESO"], "global": {"evaluations": 4},
    "local": {"evaluations": 4},
    "uncertainty": {"samples": 3, "seed": 2, "plant_scale": {"type": "uniform", "range": [0.8, 1.2]}}})");
  tune.erase("uncertainty");
  WriteWork("tune.json", tune.dump());
  const Result r = RunLine("tune -c tune.json --out tuned.json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const json t = json::parse(Slurp(Work("tuned.json")));
  std::vector<std::string> names;
  for (const json& b : t["variants"][0]["breakdown"]) names.push_back(b["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"draw_0", "draw_1", "draw_2"}));
  EXPECT_EQ(t["tune"]["uncertainty"]["samples"], 3);
  tune["tune"]["scenarios"] = json::parse(R"([{"name": "a", "set": ["sim.T=2"]}])");
  WriteWork("both.json", tune.dump());
  const Result both = RunLine("tune -c both.json --out both_tuned.json --quiet");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("tune.uncertainty: give tune.scenarios or tune.uncertainty, not both"),
            std::string::npos)
      << both.err;
  EXPECT_FALSE(fs::exists(Work("both_tuned.json")));
}

}  // namespace
}  // namespace usvtune
