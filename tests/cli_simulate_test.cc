// `usvtune simulate` through the real binary: outputs, exit statuses, and
// the promise that a config error writes nothing (docs/cli_reference.md).
// Every run is short (T ≤ 20 s), so the whole file takes about a second.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kPaperJson = std::string(USVTUNE_SOURCE_DIR) + "/configs/paper.json";
constexpr const char* kHeader =
    "t,x,y,psi,u,v,r,xd,yd,psid,tau_x,tau_y,tau_n,tauw_x,tauw_y,tauw_n,fhat_x,fhat_y,fhat_n,"
    "x_meas,y_meas,psi_meas";

// Arguments are split on spaces (CliTest::RunLine): the source path must
// not contain one.
class CliSimulate : public testing::CliTest {};

using testing::Slurp;
using Result = testing::CliResult;

std::string Conf() { return "--config " + kPaperJson; }
std::string Sim() { return "simulate " + Conf(); }

TEST_F(CliSimulate, WritesCsvAndSummaryForAShortPaperRun) {
  const Result r = RunLine(Sim() + " --set sim.T=2 --out run.csv --summary s.json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");                                                     // --quiet
  EXPECT_EQ(WorkFiles(), (std::vector<std::string>{"run.csv", "s.json"}));  // no temporaries left

  const std::string csv = Slurp(Work("run.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), kHeader);
  const CsvTable table = CsvTable::Parse(csv, "run.csv");
  EXPECT_EQ(table.rows(), 201u);  // K + 1 = T / Ts + 1
  EXPECT_EQ(table.Numeric("t").back(), 2.0);

  const json s = json::parse(Slurp(Work("s.json")));
  EXPECT_EQ(s["stable"], true);
  EXPECT_FALSE(s.contains("failure"));
  EXPECT_EQ(s["samples"], 201);
  EXPECT_EQ(s["steady_start"], 1.0);
  EXPECT_EQ(s["T"], 2.0);
  EXPECT_EQ(s["Ts"], 0.01);
  EXPECT_EQ(s["observer"], "HESO");
  EXPECT_EQ(s["observer_form"], "current");
  EXPECT_EQ(s["omega0"], json({10.0, 10.0, 10.0}));
  EXPECT_EQ(s["omegac"], json({2.0, 2.0, 2.0}));
  EXPECT_EQ(s["omegad"], json::parse("[[1.0], [1.0], [1.0]]"));
  for (const char* ch : {"x", "y", "psi"})
    for (const char* m : {"rms_error", "max_steady_error", "iae", "effort", "tau_rms"}) {
      ASSERT_TRUE(s["channels"][ch][m].is_number()) << ch << "." << m;
      EXPECT_GE(s["channels"][ch][m].get<double>(), 0.0) << ch << "." << m;
    }
  EXPECT_EQ(s["config"]["sim"]["T"], 2.0);
  EXPECT_EQ(s["config"]["vessel"]["preset"], "paper");
}

TEST_F(CliSimulate, CsvReproducesTheConformanceVector) {
  const Result r = RunLine(Sim() + " --set sim.T=20 --out run.csv --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable got = CsvTable::ReadFile(Work("run.csv").string());
  const CsvTable ref = CsvTable::ReadFile(std::string(USVTUNE_TEST_DATA_DIR) +
                                          "/vectors/paper_HESO_current_w0_10.csv");
  ASSERT_EQ(got.rows(), ref.rows());
  for (const std::string& name : ref.header()) {
    const std::vector<double> a = got.Numeric(name), b = ref.Numeric(name);
    double scale = 0.0, worst = 0.0;
    for (double x : b) scale = std::max(scale, std::abs(x));
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
    EXPECT_LE(worst, 1e-9 * std::max(scale, 1e-300)) << "column " << name;
  }
  // τ_w is eq. (36), d = [3 sin t, 3 sin(t − π/3), sin t + 3], at t_k.
  const std::vector<double> t = got.Numeric("t"), wx = got.Numeric("tauw_x"),
                            wy = got.Numeric("tauw_y"), wn = got.Numeric("tauw_n");
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(wx[k], 3 * std::sin(t[k]), 1e-12);
    EXPECT_NEAR(wy[k], 3 * std::sin(t[k] - std::numbers::pi / 3), 1e-12);
    EXPECT_NEAR(wn[k], std::sin(t[k]) + 3, 1e-12);
  }
}

TEST_F(CliSimulate, PrintsTheSummaryTable) {
  const Result r = RunLine(Sim() + " --set sim.T=2");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* part : {"rms_error", "max_steady_error", "iae", "effort", "tau_rms", "\nx ",
                           "\ny ", "\npsi ", "status: stable", "HESO"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " missing from\n" << r.out;
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{});
}

TEST_F(CliSimulate, SetChangesTheObserver) {
  const Result r = RunLine(Sim() + " --set sim.T=1 --set controller.observer=GESO -s s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(Slurp(Work("s.json")))["observer"], "GESO");
  EXPECT_NE(r.out.find("GESO"), std::string::npos) << r.out;
}

TEST_F(CliSimulate, UnstableRunStillWritesItsOutputsAndExitsZero) {
  // y starts 10 m off the reference (eq. (35)): a 0.1 m bound fails at t = 0.
  const Result r = RunLine(Sim() +
                           " --set sim.T=2 --set sim.error_bound=[0.1,0.1,0.1]"
                           " -o run.csv -s s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(Slurp(Work("s.json")));
  EXPECT_EQ(s["stable"], false);
  EXPECT_EQ(s["failure"], "tracking error bound exceeded");
  EXPECT_EQ(s["t_fail"], 0.0);
  EXPECT_EQ(CsvTable::ReadFile(Work("run.csv").string()).rows(), 1u);
  EXPECT_NE(r.out.find("UNSTABLE at t = 0 s (tracking error bound exceeded)"), std::string::npos)
      << r.out;
}

// Each config error class: exit 2, the message on stderr, no output at all.
TEST_F(CliSimulate, ConfigErrorsExitTwoAndWriteNothing) {
  WriteWork("in.csv", "t,tau_x,tau_n\n0,1,2\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"controler": {}})",
       R"(unknown key "controler" at top level; did you mean "controller"?)"},
      {R"({"controller": {"omega0": "ten"}})",
       R"(controller.omega0: "ten" must be a number > 0 or an array of 3 numbers)"},
      {R"({"controller": {"omega0": -3}})", "controller.omega0: -3 must be > 0"},
      {R"({"sim": {"initial_state": [0, 0]}})", "sim.initial_state: has 2 elements; expected 6"},
      {R"({"controller": {"observer": "HES"}})", R"("HES" is not one of LESO, GESO, HESO)"},
      {"{\n\"sim\": {\"T\": 2,,}}", "bad.json:2:16: invalid JSON"},
      {R"({"sim": {"T": 1.005}})", "sim.T: "},
      {R"({"controller": {"type": "open_loop", "input_csv": "in.csv"}})", "controller.input_csv: "},
      {R"({"controller": {"type": "pid", "kp": 3}})", R"("ki", "kd" missing)"},
  };
  for (const auto& [config, message] : cases) {
    WriteWork("bad.json", config);
    const Result r = RunLine("simulate --config bad.json --out run.csv --summary s.json");
    EXPECT_EQ(r.status, 2) << config;
    EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos)
        << "stderr: " << r.err << "\nwanted: " << message;
    EXPECT_EQ(WorkFiles(), (std::vector<std::string>{"bad.json", "in.csv"})) << config;
  }
}

TEST_F(CliSimulate, BadSetAndMissingFileExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Conf() + " --set sim.T", "--set sim.T: expected path=value"},
      {Conf() + " --set controller.omegaa=3", R"(unknown key "omegaa" in controller)"},
      {Conf() + " --set disturbance.7.value=1", "index 7 is out of range"},
      {"--config nowhere.json", "nowhere.json: cannot open the config file"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = RunLine("simulate " + args + " -o run.csv -s s.json");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{}) << args;
  }
}

TEST_F(CliSimulate, UsageErrorsExitTwo) {
  EXPECT_EQ(RunLine(Sim() + " --frobnicate").status, 2);
  EXPECT_EQ(RunLine("simulate").status, 2);  // --config is required
  EXPECT_EQ(RunLine("frobnicate").status, 2);
  EXPECT_EQ(RunLine(Sim() + " -o same.json -s ./same.json").status, 2);
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{});
}

TEST_F(CliSimulate, UnwritableOutputExitsOne) {
  const Result r = RunLine(Sim() + " --set sim.T=1 -o no/such/dir/run.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no/such/dir/run.csv"), std::string::npos) << r.err;
}

TEST_F(CliSimulate, HelpMentionsEveryFlag) {
  const Result r = RunLine("simulate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag : {"--config", "--set", "--out", "--summary", "--quiet", "--help"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag << " missing from\n" << r.out;

  const Result top = RunLine("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("simulate"), std::string::npos) << top.out;
  // No subcommand: the same help.
  const Result bare = RunLine("");
  EXPECT_EQ(bare.status, 0);
  EXPECT_NE(bare.out.find("simulate"), std::string::npos) << bare.out;
  EXPECT_EQ(RunLine("--version").status, 0);
}

// An output that resolves to an input: exit 2 before the run, the input
// untouched, nothing else written.
TEST_F(CliSimulate, OutputOverAnInputExitsTwoAndKeepsTheInput) {
  const std::string paper = Slurp(kPaperJson);
  WriteWork("p.json", paper);
  fs::create_symlink("p.json", Work("link.json"));
  WriteWork("in.csv", "t,tau_x,tau_y,tau_n\n0,1,0,0\n1,1,0,0\n");
  WriteWork("ol.json", R"({"controller": {"type": "open_loop", "input_csv": "in.csv"},
                           "sim": {"T": 1}})");
  WriteWork("ref.csv", "t,xd,yd,psid\n0,0,0,0\n1,1,0,0\n2,2,0,0\n3,3,0,0\n");
  WriteWork("rf.json", R"({"reference": {"type": "csv", "file": "ref.csv"}, "sim": {"T": 2}})");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"-c p.json -o p.json", "--out p.json is the config file (p.json)"},
      {"-c p.json -o ./p.json", "--out ./p.json is the config file"},
      {"-c p.json -s p.json", "--summary p.json is the config file"},
      {"-c p.json -o link.json", "--out link.json is the config file"},
      {"-c ./link.json -s ../work/p.json", "--summary ../work/p.json is the config file"},
      {"-c ol.json -o in.csv", "is the controller.input_csv"},
      {"-c rf.json -s ref.csv", "is the reference.file"},
  };
  const std::vector<std::string> before = WorkFiles();
  for (const auto& [args, message] : cases) {
    const Result r = RunLine("simulate " + args + " --set sim.T=1 -q");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find("it would be overwritten"), std::string::npos) << r.err;
    EXPECT_EQ(WorkFiles(), before) << args;
  }
  EXPECT_EQ(Slurp(Work("p.json")), paper);
  EXPECT_EQ(Slurp(Work("in.csv")), "t,tau_x,tau_y,tau_n\n0,1,0,0\n1,1,0,0\n");
  EXPECT_EQ(Slurp(Work("ref.csv")), "t,xd,yd,psid\n0,0,0,0\n1,1,0,0\n2,2,0,0\n3,3,0,0\n");
}

TEST_F(CliSimulate, EmptyOutputPathsAreUsageErrors) {
  for (const char* flag : {"--out", "-o", "--summary", "-s"}) {
    const Result r = Run({"simulate", "--config", kPaperJson, "--set", "sim.T=1", flag, ""});
    EXPECT_EQ(r.status, 2) << flag;
    EXPECT_NE(r.err.find(": empty path"), std::string::npos) << flag << ": " << r.err;
    EXPECT_EQ(r.out, "") << flag;  // no run
  }
}

// K = T / Ts bounded: a config error naming sim.Ts at once, not a run that
// ends in std::bad_alloc.
TEST_F(CliSimulate, TooManyStepsIsAConfigError) {
  for (const char* set : {"sim.Ts=1e-9", "sim.T=1e300"}) {
    const Result r = Run({"simulate", "--config", kPaperJson, "--set", set, "-o", "run.csv"});
    EXPECT_EQ(r.status, 2) << set << r.err;
    EXPECT_NE(r.err.find("sim.Ts: T / Ts = "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("steps; at most 1e+08 are supported"), std::string::npos) << r.err;
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{});
  }
}

// A long `simulate --out` stopped by a signal once rows are streaming out:
// 128 + the signal, no temporary, no output.
TEST_F(CliSimulate, SignalsRemoveTheTemporaryAndExit128PlusSignal) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const pid_t pid = Spawn({"simulate", "--config", kPaperJson, "--set", "sim.T=20000", "-o",
                             "run.csv", "-s", "s.json", "-q"});
    ASSERT_GT(pid, 0);
    // Rows have reached the file: the run is inside its step loop.
    const bool streaming = WaitUntil([&] {
      for (const std::string& t : Temporaries(dir_ / "work")) {
        std::error_code ec;  // the temporary may vanish between the listing and the stat
        if (t.rfind(".run.csv.tmp-", 0) == 0 && fs::file_size(Work(t), ec) > 0 && !ec) return true;
      }
      return false;
    });
    EXPECT_TRUE(streaming);
    ASSERT_EQ(::kill(pid, sig), 0);
    const Result r = Wait(pid);
    EXPECT_EQ(r.status, 128 + sig) << r.err;
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{}) << "signal " << sig;
  }
}

// A non-UTF-8 path that the summary JSON would hold (the resolved
// input_csv, under a directory named "\xFF"): exit 2 before the run. The
// CSV log holds no path and still runs.
TEST_F(CliSimulate, NonUtf8PathInTheSummaryIsRejectedUpFront) {
  const std::string bad_dir = "\xFF";
  fs::create_directory(Work(bad_dir));
  std::ofstream(Work(bad_dir) / "in.csv") << "t,tau_x,tau_y,tau_n\n0,1,0,0\n1,1,0,0\n";
  std::ofstream(Work(bad_dir) / "ol.json")
      << R"({"controller": {"type": "open_loop", "input_csv": "in.csv"}, "sim": {"T": 1}})";
  const std::string config = bad_dir + "/ol.json";
  const Result r = Run({"simulate", "--config", config, "-s", "s.json", "-o", "run.csv"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("controller.input_csv \""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\\xFF/in.csv\" is not valid UTF-8"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(Work("s.json")));
  EXPECT_FALSE(fs::exists(Work("run.csv")));
  // A config path itself is not in the summary: -c "\xFF.json" -s runs.
  fs::copy_file(kPaperJson, Work("\xFF.json"));
  const Result ok = Run({"simulate", "--config", "\xFF.json", "--set", "sim.T=1", "-s", "s.json"});
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(json::parse(Slurp(Work("s.json")))["stable"].get<bool>());
  EXPECT_EQ(Run({"simulate", "--config", config, "-o", "run.csv", "-q"}).status, 0);
}

// configs/paper.json with GESO leaves the bounds near t = 1.3 s (README):
// no steady window, so max_steady_error is undefined: nan on screen, null
// in the summary, never the 0 of a perfect run.
TEST_F(CliSimulate, UnstableRunHasNoMaxSteadyError) {
  const Result r = RunLine(Sim() + " --set controller.observer=GESO --set sim.T=20 -s s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(Slurp(Work("s.json")));
  EXPECT_EQ(s["stable"], false);
  for (const char* ch : {"x", "y", "psi"}) {
    EXPECT_TRUE(s["channels"][ch]["max_steady_error"].is_null()) << s["channels"].dump();
    EXPECT_TRUE(s["channels"][ch]["iae"].is_number()) << ch;
  }
  std::istringstream lines(r.out);
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream cells(line);
    std::string name, rms, maxe;
    cells >> name >> rms >> maxe;
    if (name != "x" && name != "y" && name != "psi") continue;
    ++rows;
    EXPECT_EQ(maxe, "nan") << line;
  }
  EXPECT_EQ(rows, 3) << r.out;
  EXPECT_NE(r.out.find("UNSTABLE at t = 1."), std::string::npos) << r.out;
}

// An open-loop run tracks nothing: its summary is the excitation and the
// state ranges, which the CSV log confirms.
TEST_F(CliSimulate, OpenLoopSummaryIsExcitationAndStateRanges) {
  WriteWork("ol.json", R"({"controller": {"type": "open_loop",
                             "excitation": {"amplitude": [20, 10, 2]}},
                           "sim": {"T": 20}})");
  const Result r = RunLine("simulate --config ol.json -o run.csv -s s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* absent : {"rms_error", "max_steady_error", "iae"}) {
    EXPECT_EQ(r.out.find(absent), std::string::npos) << absent << " in\n" << r.out;
    EXPECT_EQ(Slurp(Work("s.json")).find(absent), std::string::npos) << absent;
  }
  for (const char* part :
       {"tau_rms", "effort", "open loop: no reference is tracked", "min", "max", "\nu ", "\nr "})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " missing from\n" << r.out;
  const json s = json::parse(Slurp(Work("s.json")));
  const CsvTable log = CsvTable::ReadFile(Work("run.csv").string());
  for (const char* state : {"x", "y", "psi", "u", "v", "r"}) {
    const std::vector<double> v = log.Numeric(state);
    const json& range = s["state_range"][state];
    ASSERT_EQ(range.size(), 2u) << state;
    EXPECT_EQ(range[0].get<double>(), *std::min_element(v.begin(), v.end())) << state;
    EXPECT_EQ(range[1].get<double>(), *std::max_element(v.begin(), v.end())) << state;
    EXPECT_LT(range[0].get<double>(), range[1].get<double>()) << state;
  }
  // τ RMS per channel, as the log's τ columns give it.
  const char* tau_cols[3] = {"tau_x", "tau_y", "tau_n"};
  const char* channels[3] = {"x", "y", "psi"};
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> tau = log.Numeric(tau_cols[i]);
    double sum = 0.0;
    for (double t : tau) sum += t * t;
    EXPECT_NEAR(s["channels"][channels[i]]["tau_rms"].get<double>(), std::sqrt(sum / tau.size()),
                1e-12 * std::sqrt(sum / tau.size()));
    EXPECT_EQ(s["channels"][channels[i]].size(), 2u);  // effort, tau_rms
  }
}

}  // namespace
}  // namespace usvtune
