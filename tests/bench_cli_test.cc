// `usvtune bench` through the real binary: the output directory of
// docs/cli_reference.md, its numbers against `usvtune simulate` on the same
// settings, tuned gains, thread-count independence, the plotting-unavailable
// path, and config errors that exit 2 writing nothing. Every run is short
// (T = 4 s), so the whole file takes about a second.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs";

// The paper scenario, shortened: T = 4 s, steady window from 2 s, started
// on the reference so that every variant stays stable.
const char* kScenario = R"({
  "vessel": {"preset": "paper", "plant_scale": 1.2},
  "disturbance": [
    {"type": "sinusoid", "amplitude": [3, 3, 1], "omega": 1, "phase": [0, -1.0471975511965976, 0]},
    {"type": "bias", "value": [0, 0, 3]}
  ],
  "reference": {"type": "paper"},
  "controller": {"type": "adrc", "observer": "HESO", "omega0": 10, "omegac": 2, "omegad": 1},
  "sim": {"T": 4, "Ts": 0.01, "steady_start": 2,
          "initial_state": [0, 10, 0.09999833334166665, 0.5, 0, 0]}
})";

// Two variants on two scenarios, one of them noisy.
std::string SmallBench() {
  return std::string(R"({"base": "scenario.json", "variants": ["LESO", "HESO"],
    "scenarios": [{"name": "calm"},
                  {"name": "noisy", "config": {"noise": {"std": [0.01, 0.01, 0.001], "seed": 3}}}]})");
}

// results.csv as (scenario, variant, channel, metric) → value text.
std::map<std::string, std::string> ReadResults(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::istringstream in(Slurp(file));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "scenario,variant,channel,metric,value");
  while (std::getline(in, line)) {
    const std::size_t last = line.rfind(',');
    out[line.substr(0, last)] = line.substr(last + 1);
  }
  return out;
}

class CliBench : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    WriteWork("scenario.json", kScenario);
    WriteWork("bench.json", SmallBench());
  }
};

TEST_F(CliBench, WritesTheDirectoryAndAgreesWithSimulate) {
  const Result r = RunLine("bench --config bench.json --out out --no-plots --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  for (const char* f : {"report.md", "results.csv", "bench.json", "logs/calm/LESO.csv",
                        "logs/calm/HESO.csv", "logs/noisy/LESO.csv", "logs/noisy/HESO.csv"})
    EXPECT_TRUE(fs::is_regular_file(Work("out") / f)) << f;
  EXPECT_FALSE(fs::exists(Work("out") / "figures"));  // --no-plots

  const std::map<std::string, std::string> results = ReadResults(Work("out/results.csv"));
  // 2 scenarios × 2 variants × 3 channels × (8 metrics + stable).
  EXPECT_EQ(results.size(), 2u * 2u * 3u * 9u);

  for (const std::string variant : {"LESO", "HESO"}) {
    SCOPED_TRACE(variant);
    const Result s =
        RunLine("simulate --config scenario.json --set controller.observer=" + variant +
                " --out sim.csv --summary sim.json --quiet");
    ASSERT_EQ(s.status, 0) << s.err;
    const json summary = json::parse(Slurp(Work("sim.json")));
    for (const char* ch : {"x", "y", "psi"}) {
      const std::string key = "calm," + variant + "," + ch + ",";
      EXPECT_EQ(results.at(key + "stable"), "1");
      // 17 significant digits on both sides: the same double.
      for (const char* m : {"max_steady_error", "rms_error", "iae", "effort"})
        EXPECT_EQ(std::stod(results.at(key + m)), summary["channels"][ch][m].get<double>())
            << ch << " " << m;
      EXPECT_EQ(results.at(key + "noise_gain"), "nan");  // no noise
      EXPECT_EQ(results.at("noisy," + variant + "," + ch + ",stable"), "1");
      EXPECT_NE(results.at("noisy," + variant + "," + ch + ",noise_gain"), "nan");
    }
    // The log: the simulate columns, to the character, then f_x, f_y, f_n.
    std::istringstream bench_log(Slurp(Work("out/logs/calm/" + variant + ".csv")));
    std::istringstream sim_log(Slurp(Work("sim.csv")));
    std::string a, b;
    std::getline(bench_log, a);
    std::getline(sim_log, b);
    EXPECT_EQ(a, b + ",f_x,f_y,f_n,phat_x,phat_y,phat_n,vhat_x,vhat_y,vhat_n");
    long rows = 0;
    while (std::getline(sim_log, b)) {
      ASSERT_TRUE(std::getline(bench_log, a));
      ASSERT_EQ(a.substr(0, b.size() + 1), b + ",") << "row " << rows;
      ++rows;
    }
    EXPECT_EQ(rows, 401);
    EXPECT_FALSE(std::getline(bench_log, a));
  }

  const json manifest = json::parse(Slurp(Work("out/bench.json")));
  ASSERT_EQ(manifest["scenarios"].size(), 2u);
  EXPECT_EQ(manifest["scenarios"][0]["name"], "calm");
  EXPECT_EQ(manifest["scenarios"][0]["variants"], json({"LESO", "HESO"}));
  EXPECT_EQ(manifest["scenarios"][0]["steady_start"], 2.0);
  EXPECT_EQ(manifest["scenarios"][0]["Ts"], 0.01);
  EXPECT_EQ(manifest["scenarios"][1]["noise_std"], json({0.01, 0.01, 0.001}));
  EXPECT_EQ(manifest["scenarios"][0]["observer_form"], "current");

  const std::string report = Slurp(Work("out/report.md"));
  EXPECT_NE(report.find("## Scenario `calm`"), std::string::npos);
  EXPECT_NE(report.find("| ADRC1 (LESO) |"), std::string::npos);
  EXPECT_NE(report.find("| ADRC3 (HESO) |"), std::string::npos);
}

// The last six log columns are the observer's p̂ and v̂ (the paper's
// Figs. 9-10): close to the true pose and earth-frame velocity once the
// observer has converged, and p̂ is the estimate whose error the noise
// gain measures.
TEST_F(CliBench, LogsCarryThePositionAndVelocityEstimates) {
  ASSERT_EQ(RunLine("bench --config bench.json --out out --no-plots --quiet").status, 0);
  const CsvTable log = CsvTable::ReadFile(Work("out/logs/calm/HESO.csv").string());
  const auto col = [&](const std::string& name) { return log.Numeric(name); };
  const std::vector<double> t = col("t"), x = col("x"), y = col("y"), psi = col("psi"),
                            u = col("u"), v = col("v"), r = col("r");
  const std::vector<double> px = col("phat_x"), py = col("phat_y"), pn = col("phat_n"),
                            vx = col("vhat_x"), vy = col("vhat_y"), vn = col("vhat_n");
  ASSERT_EQ(px.size(), t.size());
  double max_p = 0.0, max_v = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 2.0) continue;
    const double c = std::cos(psi[k]), s = std::sin(psi[k]);
    max_p =
        std::max({max_p, std::abs(px[k] - x[k]), std::abs(py[k] - y[k]), std::abs(pn[k] - psi[k])});
    max_v = std::max({max_v, std::abs(vx[k] - (c * u[k] - s * v[k])),
                      std::abs(vy[k] - (s * u[k] + c * v[k])), std::abs(vn[k] - r[k])});
    moved = std::max(moved, std::abs(vx[k]));
  }
  EXPECT_LT(max_p, 1e-3);
  EXPECT_LT(max_v, 2e-2);
  EXPECT_GT(moved, 0.3);  // the surge speed of the paper reference, 0.5 m/s
}

TEST_F(CliBench, ResultsDoNotDependOnTheThreadCount) {
  ASSERT_EQ(RunLine("bench --config bench.json --out one --no-plots --quiet --threads 1").status,
            0);
  ASSERT_EQ(RunLine("bench --config bench.json --out three --no-plots --quiet --threads 3").status,
            0);
  EXPECT_EQ(Slurp(Work("one/results.csv")), Slurp(Work("three/results.csv")));
  EXPECT_EQ(Slurp(Work("one/logs/noisy/HESO.csv")), Slurp(Work("three/logs/noisy/HESO.csv")));
}

TEST_F(CliBench, TunedGainsReplaceTheSharedOnes) {
  WriteWork("tuned.json", R"({"variants": [
    {"observer": "LESO", "gains": {"omega0": [20, 20, 20], "omegac": [1.5, 1.5, 1.5]}},
    {"observer": "HESO", "gains": {"omega0": [15, 15, 15], "omegac": [2.5, 2.5, 2.5],
                                   "omegad": [1.1, 1.1, 1.1]}}]})");
  ASSERT_EQ(
      RunLine("bench --config bench.json --gains tuned.json --out out --no-plots --quiet").status,
      0);
  const std::map<std::string, std::string> results = ReadResults(Work("out/results.csv"));
  const Result s = RunLine(
      "simulate --config scenario.json --set controller.observer=HESO --set controller.omega0=15 "
      "--set controller.omegac=2.5 --set controller.omegad=1.1 --summary sim.json --quiet");
  ASSERT_EQ(s.status, 0) << s.err;
  const json summary = json::parse(Slurp(Work("sim.json")));
  for (const char* ch : {"x", "y", "psi"})
    EXPECT_EQ(std::stod(results.at(std::string("calm,HESO,") + ch + ",rms_error")),
              summary["channels"][ch]["rms_error"].get<double>());
  EXPECT_NE(Slurp(Work("out/report.md")).find("tuned, from `tuned.json`"), std::string::npos);
}

// The PID baseline as a bench column: its rows in results.csv agree with
// `simulate` of the same pid controller, its f̂ error is undefined (no
// observer), and report.md lists it in the tables.
TEST_F(CliBench, PidColumnAgreesWithSimulateAndIsInTheReport) {
  WriteWork("bench_pid.json", R"({"base": "scenario.json", "variants": ["LESO",
      {"name": "PID", "controller": {"type": "pid", "omegac": 2, "omegaf": 50}}],
    "scenarios": [{"name": "calm"}]})");
  const Result b = RunLine("bench --config bench_pid.json --out out --no-plots --quiet");
  ASSERT_EQ(b.status, 0) << b.err;
  const std::map<std::string, std::string> results = ReadResults(Work("out/results.csv"));
  WriteWork("pid.json", R"({
  "vessel": {"preset": "paper", "plant_scale": 1.2},
  "disturbance": [
    {"type": "sinusoid", "amplitude": [3, 3, 1], "omega": 1, "phase": [0, -1.0471975511965976, 0]},
    {"type": "bias", "value": [0, 0, 3]}
  ],
  "reference": {"type": "paper"},
  "controller": {"type": "pid", "omegac": 2, "omegaf": 50},
  "sim": {"T": 4, "Ts": 0.01, "steady_start": 2,
          "initial_state": [0, 10, 0.09999833334166665, 0.5, 0, 0]}
})");
  const Result s = RunLine("simulate --config pid.json --summary sim.json --quiet");
  ASSERT_EQ(s.status, 0) << s.err;
  const json summary = json::parse(Slurp(Work("sim.json")));
  for (const char* ch : {"x", "y", "psi"}) {
    // The bench and simulate share one accumulator: the same bits.
    EXPECT_EQ(std::stod(results.at(std::string("calm,PID,") + ch + ",rms_error")),
              summary["channels"][ch]["rms_error"].get<double>())
        << ch;
    EXPECT_EQ(results.at(std::string("calm,PID,") + ch + ",fhat_error_rms"), "nan") << ch;
  }
  const std::string report = Slurp(Work("out/report.md"));
  EXPECT_NE(report.find("| PID | – | 2 | ωf 50 |"), std::string::npos) << report;  // gains
  const std::size_t table3 = report.find("Max |e| over the steady window");
  ASSERT_NE(table3, std::string::npos) << report;
  EXPECT_NE(report.find("\n| PID |", table3), std::string::npos) << report;
}

TEST_F(CliBench, MissingPlotScriptIsReportedOnceAndEverythingElseWritten) {
  ::setenv("USVTUNE_PLOT_SCRIPT", (dir_ / "no_such_plot_bench.py").c_str(), 1);
  const Result r = RunLine("bench --config bench.json --out out --quiet");
  ::unsetenv("USVTUNE_PLOT_SCRIPT");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("plotting unavailable"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* f : {"report.md", "results.csv", "bench.json", "logs/calm/HESO.csv"})
    EXPECT_TRUE(fs::is_regular_file(Work("out") / f)) << f;
}

// While the plot script runs, each main run's log is also an array in
// DIR/.figure_data/<scenario>/<variant>.npy (the plot script's input, the
// CSV's numbers); it is gone from the directory that is swapped in. A stand-in
// script checks the arrays against the CSV logs (the same doubles: the CSV's
// shortest decimals read back exactly) and says what it found.
TEST_F(CliBench, ThePlotScriptGetsTheLogsAsArraysThatAreNotKept) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  WriteWork("check_arrays.py", R"(import glob, os, sys
import numpy as np
d = sys.argv[-1]
found = 0
for csv in glob.glob(os.path.join(d, "logs", "*", "*.csv")):
    s, v = csv.split(os.sep)[-2], os.path.basename(csv)[:-4]
    a = np.load(os.path.join(d, ".figure_data", s, v + ".npy"))
    b = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2).T
    found += a.shape == b.shape and np.array_equal(a, b)
os.makedirs(os.path.join(d, "figures"))
open(os.path.join(d, "figures", "found.txt"), "w").write(str(found))
)");
  ::setenv("USVTUNE_PLOT_SCRIPT", Work("check_arrays.py").c_str(), 1);
  const Result r = RunLine("bench --config bench.json --out out --quiet");
  ::unsetenv("USVTUNE_PLOT_SCRIPT");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Slurp(Work("out/figures/found.txt")), "4");  // 2 variants × 2 scenarios
  EXPECT_FALSE(fs::exists(Work("out/.figure_data")));
}

// A plot script that declares --wait-for-go (apps/plot_script.h) is started
// before the runs, so that its imports overlap them, and told "go" on its
// standard input once the directory is complete. (Whether it started before
// results.csv appeared is a race with these 4-s runs, so it is not asserted.)
// The stand-in notes its flag, the line it read and what DIR held then:
// results.csv and every log.
TEST_F(CliBench, AWaitingPlotScriptIsToldGoOnceTheDirectoryIsComplete) {
  if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/python3";
  WriteWork("waiting_plot.py", R"(# usvtune-plot-protocol: --wait-for-go
import glob, os, sys
d = sys.argv[-1]
flag = "--wait-for-go" in sys.argv
line = sys.stdin.readline().strip()
logs = len(glob.glob(os.path.join(d, "logs", "*", "*.csv")))
complete = os.path.exists(os.path.join(d, "results.csv"))
os.makedirs(os.path.join(d, "figures"))
open(os.path.join(d, "figures", "seen.txt"), "w").write(f"{flag} {line} {complete} {logs}")
)");
  ::setenv("USVTUNE_PLOT_SCRIPT", Work("waiting_plot.py").c_str(), 1);
  const Result r = RunLine("bench --config bench.json --out out --quiet");
  ::unsetenv("USVTUNE_PLOT_SCRIPT");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Slurp(Work("out/figures/seen.txt")), "True go True 4");  // 2 variants × 2 scenarios
}

// "logs": "none" writes no log and, as the figures draw the logs, does not
// run the plot script (a missing one is not even reported); "all" adds one
// log per study run, the same columns as a main run's.
TEST_F(CliBench, LogsNoneAndAll) {
  ::setenv("USVTUNE_PLOT_SCRIPT", (dir_ / "no_such_plot_bench.py").c_str(), 1);
  const Result none = RunLine("bench --config bench.json --out none --set logs=none");
  ::unsetenv("USVTUNE_PLOT_SCRIPT");
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_EQ(none.err, "");
  EXPECT_FALSE(fs::exists(Work("none/logs")));
  EXPECT_FALSE(fs::exists(Work("none/figures")));
  EXPECT_EQ(json::parse(Slurp(Work("none/bench.json")))["logs"], "none");
  ASSERT_EQ(RunLine("bench --config bench.json --out drawn --no-plots --quiet").status, 0);
  EXPECT_EQ(json::parse(Slurp(Work("drawn/bench.json")))["logs"], "drawn");
  // The same numbers with or without logs.
  EXPECT_EQ(Slurp(Work("none/results.csv")), Slurp(Work("drawn/results.csv")));

  WriteWork("studies.json", R"({"base": "scenario.json", "variants": ["HESO"], "logs": "all",
    "scenarios": [{"name": "calm"}],
    "studies": {"omega0_sweep": {"scenario": "calm", "omega0": [5, 20]},
                "discretization": {"scenario": "calm", "Ts": [0.005], "forms": ["predictive"]}}})");
  ASSERT_EQ(RunLine("bench --config studies.json --out all --no-plots --quiet").status, 0);
  const std::string header = Slurp(Work("all/logs/calm/HESO.csv")).substr(0, 300);
  for (const char* f : {"omega0_sweep/HESO_omega0=5.csv", "omega0_sweep/HESO_omega0=20.csv",
                        "discretization/predictive_Ts=0.005_HESO.csv"}) {
    SCOPED_TRACE(f);
    const fs::path log = Work("all/study_logs") / f;
    ASSERT_TRUE(fs::is_regular_file(log));
    EXPECT_EQ(Slurp(log).substr(0, header.find('\n')), header.substr(0, header.find('\n')));
  }
  // T = 4 s at Ts = 0.005: 801 rows and the header.
  const std::string disc =
      Slurp(Work("all/study_logs/discretization/predictive_Ts=0.005_HESO.csv"));
  EXPECT_EQ(std::count(disc.begin(), disc.end(), '\n'), 802);
  EXPECT_EQ(std::distance(fs::directory_iterator(Work("all/study_logs/omega0_sweep")),
                          fs::directory_iterator()),
            2);
}

// Each bad input: exit 2, a message naming the file and what is wrong, and
// no output directory.
struct BadCase {
  std::string name, bench, flags, expected;
};

TEST_F(CliBench, ConfigErrorsExit2AndWriteNothing) {
  const std::vector<BadCase> cases = {
      {"unknown scenario key", R"({"base": "scenario.json", "scenarios": [{"nmae": "calm"}]})", "",
       "bad.json: unknown key \"nmae\" in scenarios[0]; did you mean \"name\"?"},
      {"unknown variant", R"({"base": "scenario.json", "variants": ["LESSO"],
                              "scenarios": [{"name": "calm"}]})",
       "", "bad.json: variants[0]: \"LESSO\" is not one of"},
      {"unknown key inside a scenario config",
       R"({"base": "scenario.json", "scenarios": [{"name": "calm", "config": {"controler": {}}}]})",
       "",
       "bad.json: scenario \"calm\", variant \"LESO\": unknown key \"controler\" at top level; did "
       "you mean \"controller\"?"},
      {"bad value inside a scenario",
       R"({"base": "scenario.json", "scenarios": [{"name": "calm", "set": ["controller.omega0=-3"]}]})",
       "", "controller.omega0: -3 must be > 0"},
      {"unknown study scenario",
       R"({"base": "scenario.json", "scenarios": [{"name": "calm"}],
           "studies": {"omega0_sweep": {"scenario": "clam", "omega0": [5]}}})",
       "",
       "studies.omega0_sweep.scenario: \"clam\" is not one of the scenarios (calm); did you mean "
       "\"calm\"?"},
      {"comma in a label",
       R"({"base": "scenario.json", "scenarios": [{"name": "calm"}],
           "variants": [{"name": "HESO[1,2]", "controller": {"observer": "HESO", "omegad": [1, 2]}}]})",
       "", "variants[0].name: \"HESO[1,2]\" must not contain commas"},
      {"bad logs mode",
       R"({"base": "scenario.json", "scenarios": [{"name": "calm"}], "logs": "drwan"})", "",
       "bad.json: logs: \"drwan\" is not one of"},
      {"bad logs mode from --set", SmallBench(), "--set logs=some",
       "bad.json: logs: \"some\" is not one of"},
      {"missing gains file", SmallBench(), "--gains missing.json",
       "missing.json: no such gains file"},
      {"gains file without the variant", SmallBench(), "--gains tuned.json",
       "tuned.json: no tuned gains for HESO"},
  };
  WriteWork("tuned.json", R"({"variants": [
    {"observer": "LESO", "gains": {"omega0": [20, 20, 20], "omegac": [1.5, 1.5, 1.5]}}]})");
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    WriteWork("bad.json", c.bench);
    const Result r = RunLine("bench --config bad.json --out out --no-plots " + c.flags);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err << "\nexpected: " << c.expected;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(Work("out")));
  }
}

}  // namespace
}  // namespace usvtune
