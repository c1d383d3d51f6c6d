// `usvtune identify` through the real binary: the shipped experiment and
// ident configs end to end (simulate → identify → hull.json → simulate
// with vessel.params_file), and every bad-input class of the issue
// exiting with status 2, its message naming the file, line and column,
// and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/model/vessel_model.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs/";

class CliIdentify : public testing::CliTest {
 protected:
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
  MakeExperimentLog("a.csv");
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
  MakeExperimentLog("exp.csv");
  WriteWork("bad.json", R"({"segment_lenght": 5})");
  ExpectRejected("exp.csv", {"bad.json", "unknown key \"segment_lenght\"", "segment_length"},
                 " --config bad.json");
  ExpectRejected("exp.csv", {"holdout: 0.95 must be in [0, 0.9]"}, " --set holdout=0.95");
  // IsValid's field names come out as the config's keys.
  ExpectRejected("exp.csv", {"warnings.correlation: 1.5 must be in (0, 1]"},
                 " --set warnings.correlation=1.5");
  ExpectRejected("exp.csv", {"fixed.m33", "must be > 0"}, " --set fixed.m33=-1");
  ExpectRejected("exp.csv", {"missing column \"x_m\""}, " --set columns.x=x_m");
  ExpectRejected("nothere.csv", {"nothere.csv", "cannot open"});
  const Result none = RunLine("identify --out hull.json");
  EXPECT_EQ(none.status, 2);
  EXPECT_FALSE(fs::exists(Work("hull.json")));
}

// Bounds that used to be found by counting samples one at a time (minutes,
// or never for 1e308 or a 2^32 + 1 s segment): now closed form, rejected at
// once by the log reader with the key and value in the message.
TEST_F(CliIdentify, HugeSegmentLengthOrNanosecondTimeIsRejectedAtOnce) {
  MakeExperimentLog("exp.csv");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1e9",
       "segment_length = 1e+09 s segment plus holdout = 0.2 (20 %) needs at least "
       "25000000001"},
      {"4294967297", "segment_length = 4294967297 s"},
      {"1e308", "segment_length = 1e+308 s"}};
  for (const auto& [len, shown] : cases) {
    const auto start = std::chrono::steady_clock::now();
    ExpectRejected("exp.csv", {"exp.csv:", "only 601 samples", shown},
                   " --set segment_length=" + len);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0)
        << len;
  }
  // The same log with t in ns read as s: Ts = 5e-11 s, a 5 s segment is 1e11 samples.
  std::vector<std::string> rows = GoodRows(600, 5e-11);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    char t[32];
    std::snprintf(t, sizeof t, "%.17g", double(k) * 5e-11);
    rows[k] = std::string(t) + ",0,0,0,1,0,0";
  }
  WriteLog("ns.csv", rows);
  ExpectRejected("ns.csv",
                 {"ns.csv:", "Ts = 5.0000", "segment_length = 5 s", "at least 125000000001"});
}

TEST_F(CliIdentify, TinyHoldoutKeepsOneSample) {
  // 1e-20 and 1e-300 are in [0, 0.9]: the hold-out is one sample, not an
  // endless search for a log long enough.
  MakeExperimentLog("exp.csv");
  for (const std::string h : {"1e-20", "1e-300"}) {
    const Result r = RunLine("identify --log exp.csv --config " + kConfigs +
                             "ident_cybership2.json --set holdout=" + h + " --out hull.json -q");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "") << "-q must print nothing on success";
    const json hull = json::parse(Slurp(Work("hull.json")));
    EXPECT_EQ(hull["samples"]["validation"].get<long>(), 1) << hull["samples"];
    fs::remove(Work("hull.json"));
  }
}

// A fit that determines nothing is not a result: exit 3, the parameters
// named, no hull.json; under -q nothing but that line on stderr (no glog
// or CHOLMOD lines from Ceres).
TEST_F(CliIdentify, UnexcitedLogFailsNamingTheParameters) {
  std::vector<std::string> rows;
  for (int k = 0; k < 200; ++k) rows.push_back(std::to_string(k * 0.1) + ",0,0,0,0,0,0");
  WriteLog("zero.csv", rows);
  const Result r = RunLine("identify --log zero.csv --out hull.json -q");
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("the fit failed: the logs do not determine m11, m22, m33, Xu, Yv, Nr, "
                       "Xuu, Yvv, Nrr"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(Work("hull.json")));
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{"zero.csv"});
  // Without -q the table is shown (std and intervals "-"), still exit 3.
  const Result loud = RunLine("identify --log zero.csv --out hull.json");
  EXPECT_EQ(loud.status, 3);
  EXPECT_NE(loud.out.find("undetermined"), std::string::npos) << loud.out;
  EXPECT_FALSE(fs::exists(Work("hull.json")));
}

// One cell of the log's x_meas column (data row `row`, from 0) set to `value`.
std::string WithCell(std::string text, int row, const std::string& value) {
  const std::size_t header_end = text.find('\n');
  const std::string header = text.substr(0, header_end);
  int column = 0;
  for (std::size_t p = 0; p < header.find("x_meas"); ++p) column += header[p] == ',';
  std::size_t cell = header_end + 1;
  for (int k = 0; k < row; ++k) cell = text.find('\n', cell) + 1;
  for (int c = 0; c < column; ++c) cell = text.find(',', cell) + 1;
  text.replace(cell, text.find_first_of(",\n", cell) - cell, value);
  return text;
}

TEST_F(CliIdentify, AbsurdLogCellIsRejectedOrFailsTheFit) {
  // One 1e308 in x_meas used to give exit 0, solver status failure and a
  // hull.json usable as params_file. Its square overflows: a bad log.
  MakeExperimentLog("exp.csv");
  const std::string good = Slurp(Work("exp.csv"));
  WriteWork("exp.csv", WithCell(good, 9, "1e308"));
  const std::string run =
      "identify --log exp.csv --config " + kConfigs + "ident_cybership2.json --out hull.json -q";
  Result r = RunLine(run);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("exp.csv: sample 9"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("x = 1e+308 is too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("hull.json")));
  // 1e20 m is representable but breaks the integration at the start: Ceres
  // fails, and that is exit 3 with one line on stderr (no glog lines, no
  // CHOLMOD line on stdout) and nothing written.
  WriteWork("exp.csv", WithCell(good, 9, "1e20"));
  r = RunLine(run);
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("usvtune identify: error: the fit failed: Ceres failed (FAILURE)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(Work("hull.json")));
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{"exp.csv"});
}

}  // namespace
}  // namespace usvtune
