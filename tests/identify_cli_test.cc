// `usvtune identify` through the real binary: the shipped experiment and
// ident configs end to end (simulate → identify → hull.json → simulate
// with vessel.params_file), and every bad-input class of the issue
// exiting with status 2, its message naming the file, line and column,
// and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/vessel_model.h"
#include "tests/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs/";

class CliIdentify : public testing::CliTest {
 protected:
  // A good small log: 30 s of the shipped experiment at 20 Hz.
  void MakeLog(const std::string& name) {
    const Result r = RunLine("simulate --config " + kConfigs +
                             "experiment_cybership2.json --set sim.T=30 --quiet --out " + name);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // A log CSV from rows of "t,x,y,psi,tau_x,tau_y,tau_n" text.
  void WriteLog(const std::string& name, const std::vector<std::string>& rows,
                const std::string& header = "t,x,y,psi,tau_x,tau_y,tau_n") {
    std::string s = header + "\n";
    for (const std::string& r : rows) s += r + "\n";
    WriteWork(name, s);
  }
  std::vector<std::string> GoodRows(int n, double dt = 0.1) {
    std::vector<std::string> rows;
    for (int k = 0; k < n; ++k) rows.push_back(std::to_string(k * dt) + ",0,0,0,1,0,0");
    return rows;
  }
  // Runs identify on `log`, expects status 2, the message parts, and no
  // hull.json.
  void ExpectRejected(const std::string& log, const std::vector<std::string>& parts,
                      const std::string& extra = "") {
    const Result r = RunLine("identify --log " + log + " --out hull.json" + extra);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    for (const std::string& p : parts)
      EXPECT_NE(r.err.find(p), std::string::npos) << "missing \"" << p << "\" in: " << r.err;
    EXPECT_FALSE(fs::exists(Work("hull.json")));
  }
};

TEST_F(CliIdentify, ShippedExperimentEndToEnd) {
  const Result sim =
      RunLine("simulate --config " + kConfigs + "experiment_cybership2.json --quiet --out exp.csv");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const Result r = RunLine("identify --log exp.csv --config " + kConfigs +
                           "ident_cybership2.json --out hull.json");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* part :
       {"parameter", "estimate", "95% interval", "m11", "Nrr", "NRMSE", "ceres:"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " not in:\n" << r.out;
  const json hull = json::parse(Slurp(Work("hull.json")));
  const HullParams truth = Cybership2Hull();
  // Positions only, σ = 1 cm / 1 mrad, 96 s at 20 Hz: each estimate within
  // 4 of its own std of the truth (a 6e-5 two-sided chance each), and the
  // interval, std, NRMSE, solver and warning entries present.
  for (int i = 0; i < HullParams::kSize; ++i) {
    const std::string n(HullParams::kNames[i]);
    const double est = hull["params"][n].get<double>(), sd = hull["std"][n].get<double>();
    EXPECT_LT(std::abs(est - truth[i]), 4 * sd) << n << " = " << est << " ± " << sd;
    EXPECT_LE(hull["ci95"][n][0].get<double>(), est);
    EXPECT_GE(hull["ci95"][n][1].get<double>(), est);
  }
  EXPECT_EQ(hull["correlation"]["matrix"].size(), 9u);
  EXPECT_TRUE(hull["nrmse"]["validation"]["x"].is_number());
  EXPECT_TRUE(hull["noise_std"]["x"]["estimated"].get<bool>());
  EXPECT_NEAR(hull["noise_std"]["x"]["value"].get<double>(), 0.01, 0.002);
  EXPECT_GT(hull["solver"]["iterations"].get<int>(), 0);
  EXPECT_TRUE(hull["solver"]["termination"].is_string());
  EXPECT_TRUE(hull["warnings"].is_array());

  // hull.json as vessel.params_file: the scenario's coefficients are θ̂;
  // an explicit vessel.params key still overrides the file.
  WriteWork("use.json",
            R"({"vessel": {"preset": "cybership2", "params_file": "hull.json",
                           "params": {"m33": 3.5}}, "sim": {"T": 1}})");
  const Result use = RunLine("simulate --config use.json --summary s.json --quiet");
  ASSERT_EQ(use.status, 0) << use.err;
  const json s = json::parse(Slurp(Work("s.json")));
  for (int i = 0; i < HullParams::kSize; ++i) {
    const std::string n(HullParams::kNames[i]);
    const double want = n == "m33" ? 3.5 : hull["params"][n].get<double>();
    EXPECT_EQ(s["config"]["vessel"]["params"][n].get<double>(), want) << n;
  }
}

TEST_F(CliIdentify, BadParamsFileIsAConfigError) {
  WriteWork("use.json", R"({"vessel": {"params_file": "missing.json"}, "sim": {"T": 1}})");
  Result r = RunLine("simulate --config use.json --summary s.json --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("vessel.params_file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  WriteWork("hull.json", R"({"params": {"m11": -1}})");
  WriteWork("use.json", R"({"vessel": {"params_file": "hull.json"}, "sim": {"T": 1}})");
  r = RunLine("simulate --config use.json --summary s.json --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("params.m11: -1 must be > 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("s.json")));
}

TEST_F(CliIdentify, TwoLogsAreFittedJointly) {
  MakeLog("a.csv");
  const Result b = RunLine("simulate --config " + kConfigs +
                           "experiment_cybership2.json --set sim.T=30 --set noise.seed=8 "
                           "--set controller.excitation.seed=3 --quiet --out b.csv");
  ASSERT_EQ(b.status, 0) << b.err;
  const Result r = RunLine("identify --log a.csv --log b.csv --config " + kConfigs +
                           "ident_cybership2.json --out hull.json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const json hull = json::parse(Slurp(Work("hull.json")));
  EXPECT_EQ(hull["logs"], json({"a.csv", "b.csv"}));
  // 2 × 24 s of estimation part in 5 s segments: 4 each.
  EXPECT_EQ(hull["solver"]["segments"].get<int>(), 8);
}

TEST_F(CliIdentify, MissingColumn) {
  std::vector<std::string> rows;
  for (int k = 0; k < 100; ++k) rows.push_back(std::to_string(k * 0.1) + ",0,0,0,1,0");
  WriteLog("bad.csv", rows, "t,x,y,psi,tau_x,tau_n");
  ExpectRejected("bad.csv", {"bad.csv:1:", "missing column \"tau_y\""});
}

TEST_F(CliIdentify, NonNumericNanAndInfCells) {
  for (const std::string bad : {"abc", "nan", "inf"}) {
    std::vector<std::string> rows = GoodRows(100);
    rows[5] = "0.5,0," + bad + ",0,1,0,0";
    WriteLog("bad.csv", rows);
    ExpectRejected("bad.csv", {"bad.csv:7:", "column 3 \"y\""});
  }
}

TEST_F(CliIdentify, TimeNotStrictlyIncreasing) {
  std::vector<std::string> rows = GoodRows(100);
  rows[10] = "0.9,0,0,0,1,0,0";
  WriteLog("bad.csv", rows);
  ExpectRejected("bad.csv", {"bad.csv:12:", "column 1 \"t\"", "strictly increasing"});
}

TEST_F(CliIdentify, IrregularSampling) {
  std::vector<std::string> rows = GoodRows(100);
  rows.erase(rows.begin() + 40);
  WriteLog("bad.csv", rows);
  ExpectRejected("bad.csv", {"bad.csv:42:", "column 1 \"t\"", "irregular sampling"});
}

TEST_F(CliIdentify, TooFewSamplesForTheSegmentLength) {
  WriteLog("short.csv", GoodRows(40));  // 3.9 s at 10 Hz; a 5 s segment needs 64 samples
  ExpectRejected("short.csv", {"short.csv:41:", "column 1 \"t\"", "at least 64"});
  // A shorter segment makes the same log acceptable to the reader.
  const Result r = RunLine("identify --log short.csv --set segment_length=1 --quiet");
  EXPECT_NE(r.status, 2) << r.err;
}

TEST_F(CliIdentify, ConfigAndUsageErrors) {
  MakeLog("exp.csv");
  WriteWork("bad.json", R"({"segment_lenght": 5})");
  ExpectRejected("exp.csv", {"bad.json", "unknown key \"segment_lenght\"", "segment_length"},
                 " --config bad.json");
  ExpectRejected("exp.csv", {"holdout", "must be <= 0.9"}, " --set holdout=0.95");
  ExpectRejected("exp.csv", {"fixed.m33", "must be > 0"}, " --set fixed.m33=-1");
  ExpectRejected("exp.csv", {"missing column \"x_m\""}, " --set columns.x=x_m");
  ExpectRejected("nothere.csv", {"nothere.csv", "cannot open"});
  const Result none = RunLine("identify --out hull.json");
  EXPECT_EQ(none.status, 2);
  EXPECT_FALSE(fs::exists(Work("hull.json")));
}

}  // namespace
}  // namespace usvtune
