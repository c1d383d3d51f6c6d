// `usvtune bench --out DIR` as a whole, through the real binary: DIR is
// built beside itself and swapped in, so a rerun leaves nothing of the old
// run and a signal (during the runs or during the plotting child) leaves
// the old DIR as it was and no staging directory; an input inside DIR, or
// a DIR that is not a bench directory, is refused before any work; a
// non-UTF-8 path reaches bench.json as U+FFFD; report.md lists every
// variant's gains.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const char* kScenario = R"({
  "vessel": {"preset": "paper", "plant_scale": 1.2},
  "disturbance": [{"type": "sinusoid", "amplitude": [3, 3, 1], "omega": 1}],
  "reference": {"type": "paper"},
  "controller": {"type": "adrc", "observer": "HESO", "omega0": 10, "omegac": 2, "omegad": 1},
  "sim": {"T": 4, "Ts": 0.01, "steady_start": 2,
          "initial_state": [0, 10, 0.09999833334166665, 0.5, 0, 0]}
})";

const char* kTwoScenarios = R"({"base": "scenario.json", "variants": ["LESO", "HESO"],
  "scenarios": [{"name": "calm"},
                {"name": "noisy", "config": {"noise": {"std": [0.01, 0.01, 0.001], "seed": 3}}}]})";

const char* kOneScenario = R"({"base": "scenario.json", "variants": ["LESO", "HESO"],
  "scenarios": [{"name": "calm"}]})";

// Several seconds of unlogged study runs (T = 100 s each) after a small
// main matrix, so that a signal lands while the runs are going.
std::string LongBench() {
  std::string w;
  for (int i = 0; i < 300; ++i) {
    if (i) w += ',';
    w += std::to_string(5 + 0.1 * i);
  }
  std::string doc = R"({"base": "scenario.json", "variants": ["LESO", "HESO"],
    "scenarios": [{"name": "calm"}, {"name": "long", "set": ["sim.T=100"]}],
    "studies": {"omega0_sweep": {"scenario": "long", "omega0": [)";
  doc += w;
  doc += "]}}}";
  return doc;
}

class BenchOutputDir : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    WriteWork("scenario.json", kScenario);
    WriteWork("two.json", kTwoScenarios);
    WriteWork("one.json", kOneScenario);
  }

  // Every path under `dir`, relative to it, sorted.
  static std::vector<std::string> Tree(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      out.push_back(fs::relative(e.path(), dir).string());
    std::sort(out.begin(), out.end());
    return out;
  }

  // Waits up to 30 s for `path` to exist.
  static bool AwaitPath(const fs::path& path) {
    for (int i = 0; i < 30000; ++i) {
      if (fs::exists(path)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
};

TEST_F(BenchOutputDir, ARerunLeavesNothingOfTheOldRun) {
  ASSERT_EQ(RunLine("bench -c two.json -o out --no-plots -q").status, 0);
  ASSERT_TRUE(fs::exists(Work("out/logs/noisy/HESO.csv")));
  WriteWork("out/notes.txt", "left by hand\n");
  const Result r = RunLine("bench -c one.json -o out --no-plots -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Tree(Work("out")),
            (std::vector<std::string>{"bench.json", "logs", "logs/calm", "logs/calm/HESO.csv",
                                      "logs/calm/LESO.csv", "report.md", "results.csv"}));
  EXPECT_EQ(json::parse(Slurp(Work("out/bench.json")))["scenarios"].size(), 1u);
  // No staging or set-aside directory next to it.
  EXPECT_EQ(WorkFiles(),
            (std::vector<std::string>{"one.json", "out", "scenario.json", "two.json"}));
}

TEST_F(BenchOutputDir, AStagingDirectoryOfAKilledBenchIsRemovedByTheNextRun) {
  // 999999999 is above any pid_max (at most 2^22): that process is gone.
  fs::create_directories(Work("out.tmp-999999999/logs/calm"));
  WriteWork("out.tmp-999999999/logs/calm/LESO.csv", "t\n0\n");
  // A live process's staging directory (ours: the test's) is another
  // bench at work and stays.
  const std::string live = "out.tmp-" + std::to_string(::getpid());
  fs::create_directories(Work(live));
  WriteWork(live + "/keep.txt", "busy\n");
  const Result r = RunLine("bench -c one.json -o out --no-plots -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(WorkFiles(),
            (std::vector<std::string>{"one.json", "out", live, "scenario.json", "two.json"}));
}

TEST_F(BenchOutputDir, ATrailingSlashAndANewParentAreFine) {
  const Result r = RunLine("bench -c one.json -o new/parent/out/ --no-plots -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(Work("new/parent/out/bench.json")));
  EXPECT_EQ(Tree(Work("new")).size(), 2u + 7u);  // parent, parent/out and its 7 entries
}

TEST_F(BenchOutputDir, ASignalDuringTheRunsLeavesTheOldDirectoryAndNoStaging) {
  ASSERT_EQ(RunLine("bench -c two.json -o out --no-plots -q").status, 0);
  const std::string old_manifest = Slurp(Work("out/bench.json"));
  const std::string old_results = Slurp(Work("out/results.csv"));
  const std::vector<std::string> old_tree = Tree(Work("out"));
  WriteWork("long.json", LongBench());
  for (const int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig);
    const pid_t pid =
        Spawn({"bench", "-c", "long.json", "-o", "out", "--no-plots", "-q", "--threads", "1"});
    const fs::path staging = Work("out.tmp-" + std::to_string(pid));
    ASSERT_TRUE(AwaitPath(staging / "logs" / "calm"));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ::kill(pid, sig);
    const Result r = Wait(pid);
    EXPECT_EQ(r.status, 128 + sig) << r.err;
    EXPECT_NE(r.err.find("interrupted by SIG"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(staging));
    EXPECT_EQ(WorkFiles(), (std::vector<std::string>{"long.json", "one.json", "out",
                                                     "scenario.json", "two.json"}));
    EXPECT_EQ(Tree(Work("out")), old_tree);
    EXPECT_EQ(Slurp(Work("out/bench.json")), old_manifest);
    EXPECT_EQ(Slurp(Work("out/results.csv")), old_results);
  }
}

TEST_F(BenchOutputDir, ASignalDuringThePlotStopsTheChildAndKeepsTheOldDirectory) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  ASSERT_EQ(RunLine("bench -c two.json -o out --no-plots -q").status, 0);
  const std::vector<std::string> old_tree = Tree(Work("out"));
  const fs::path child_pid = dir_ / "child.pid";
  // A "plot script" that says who it is, then hangs.
  std::ofstream(dir_ / "slow_plot.py")
      << "import os, sys, time\n"
      << "open(" << json(child_pid.string()).dump() << ", 'w').write(str(os.getpid()))\n"
      << "time.sleep(120)\n";
  ::setenv("USVTUNE_PLOT_SCRIPT", (dir_ / "slow_plot.py").c_str(), 1);
  const pid_t pid = Spawn({"bench", "-c", "one.json", "-o", "out", "-q"});
  ::unsetenv("USVTUNE_PLOT_SCRIPT");
  ASSERT_TRUE(AwaitPath(child_pid));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto start = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  const Result r = Wait(pid);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_EQ(r.status, 143) << r.err;
  const pid_t child = std::stoi(Slurp(child_pid));
  EXPECT_EQ(::kill(child, 0), -1);  // gone (and reaped by bench)
  EXPECT_EQ(errno, ESRCH);
  EXPECT_EQ(Tree(Work("out")), old_tree);
  EXPECT_FALSE(fs::exists(Work("out.tmp-" + std::to_string(pid))));
}

// The figures are drawn into the staging directory and swapped in with the
// rest; the script's list of files (under the staging name) is not shown.
TEST_F(BenchOutputDir, FiguresArePartOfTheSwappedRunAndQuietMeansQuiet) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const Result r = RunLine("bench -c one.json -o out -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  for (const char* f : {"xy_calm.png", "states_calm.png", "table3_calm.png"})
    EXPECT_TRUE(fs::is_regular_file(Work("out/figures") / f)) << f;
  EXPECT_EQ(WorkFiles(),
            (std::vector<std::string>{"one.json", "out", "scenario.json", "two.json"}));
}

TEST_F(BenchOutputDir, AnInputInsideTheOutputDirectoryExits2BeforeAnyWork) {
  ASSERT_EQ(RunLine("bench -c one.json -o out --no-plots -q").status, 0);
  const std::string manifest = Slurp(Work("out/bench.json"));
  WriteWork("out/tuned.json", R"({"variants": [
    {"observer": "LESO", "gains": {"omega0": [20, 20, 20], "omegac": [1.5, 1.5, 1.5]}},
    {"observer": "HESO", "gains": {"omega0": [15, 15, 15], "omegac": [2.5, 2.5, 2.5],
                                   "omegad": [1.1, 1.1, 1.1]}}]})");
  WriteWork("out/scenario.json", kScenario);
  WriteWork("out/hull.json", R"({"params": {"m11": 25}})");
  WriteWork("out/ref.csv", "t,xd,yd,psid\n0,0,0,0\n2,1,0,0\n4,2,0,0\n6,3,0,0\n");
  WriteWork("base_inside.json", R"({"base": "out/scenario.json", "scenarios": [{"name": "a"}]})");
  WriteWork("hull_inside.json", R"({"base": "scenario.json", "variants": ["LESO"],
    "scenarios": [{"name": "a", "set": ["vessel.params_file=\"out/hull.json\""]}]})");
  WriteWork("ref_inside.json", R"({"base": "scenario.json", "variants": ["LESO"],
    "scenarios": [{"name": "a", "config": {"reference": {"type": "csv", "file": "out/ref.csv"}}}]})");
  struct Case {
    std::string line, expected;
  };
  const std::vector<Case> cases = {
      {"bench -c one.json -o out --gains out/tuned.json",
       "the --gains file (out/tuned.json) lies inside --out out"},
      {"bench -c out/../one.json -o . ", "the config file (out/../one.json) lies inside --out ."},
      {"bench -c one.json -o one.json", "the config file (one.json) lies inside --out one.json"},
      {"bench -c base_inside.json -o out", "the base config ("},
      {"bench -c hull_inside.json -o ./out", "vessel.params_file ("},
      {"bench -c ref_inside.json -o out/", "reference.file ("},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    const Result r = RunLine(c.line + " --no-plots");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("which is replaced as a whole"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(Slurp(Work("out/bench.json")), manifest);
    EXPECT_TRUE(fs::exists(Work("out/tuned.json")));
  }
}

TEST_F(BenchOutputDir, ADirectoryThatIsNotABenchOutputIsNotReplaced) {
  fs::create_directory(Work("mine"));
  WriteWork("mine/keep.txt", "precious\n");
  WriteWork("file.txt", "x\n");
  for (const std::string out : {"mine", "file.txt", ".."}) {
    SCOPED_TRACE(out);
    const Result r = Run({"bench", "-c", "one.json", "-o", out, "--no-plots"});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--out " + out), std::string::npos) << r.err;
  }
  EXPECT_EQ(Slurp(Work("mine/keep.txt")), "precious\n");
  EXPECT_EQ(Slurp(Work("file.txt")), "x\n");
  // An empty directory is fine.
  fs::create_directory(Work("empty"));
  EXPECT_EQ(RunLine("bench -c one.json -o empty --no-plots -q").status, 0);
  EXPECT_TRUE(fs::exists(Work("empty/bench.json")));
}

TEST_F(BenchOutputDir, NonUtf8PathsBecomeReplacementCharactersInTheOutputs) {
  const std::string config = "\xff\xfe.json", out = "out\xff";
  WriteWork(config, kOneScenario);
  const Result r = Run({"bench", "-c", config, "-o", out, "--no-plots", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json manifest = json::parse(Slurp(Work(out) / "bench.json"));
  // One U+FFFD per invalid byte.
  EXPECT_EQ(manifest["config"], "\xef\xbf\xbd\xef\xbf\xbd.json");
  EXPECT_NE(Slurp(Work(out) / "report.md").find("Config: `\xef\xbf\xbd\xef\xbf\xbd.json`"),
            std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(Work(out) / "logs/calm/HESO.csv"));
}

TEST_F(BenchOutputDir, TheReportListsEachVariantsOwnGains) {
  WriteWork("tuned.json", R"({"variants": [
    {"observer": "LESO", "gains": {"omega0": [20, 20, 20], "omegac": [1.5, 1.5, 1.5]}},
    {"observer": "HESO", "gains": {"omega0": [15, 15, 12], "omegac": [2.5, 2.5, 2.5],
                                   "omegad": [1.1, 1.1, 1.1]}}]})");
  ASSERT_EQ(RunLine("bench -c two.json --gains tuned.json -o out --no-plots -q").status, 0);
  const std::string report = Slurp(Work("out/report.md"));
  for (const char* scenario : {"## Scenario `calm`", "## Scenario `noisy`"}) {
    SCOPED_TRACE(scenario);
    const std::size_t at = report.find(scenario);
    ASSERT_NE(at, std::string::npos);
    const std::string section = report.substr(at, report.find("## ", at + 3) - at);
    EXPECT_NE(section.find("| variant | ω0 | ωc | ωd |"), std::string::npos) << section;
    EXPECT_NE(section.find("| ADRC1 (LESO) | 20 | 1.5 | – |"), std::string::npos) << section;
    EXPECT_NE(section.find("| ADRC3 (HESO) | 15 / 15 / 12 | 2.5 | 1.1 |"), std::string::npos)
        << section;
  }
  // The shared gains: the scenario's, the same for both.
  ASSERT_EQ(RunLine("bench -c one.json -o shared --no-plots -q").status, 0);
  const std::string shared = Slurp(Work("shared/report.md"));
  EXPECT_NE(shared.find("| ADRC1 (LESO) | 10 | 2 | – |"), std::string::npos) << shared;
  EXPECT_NE(shared.find("| ADRC3 (HESO) | 10 | 2 | 1 |"), std::string::npos) << shared;
}

}  // namespace
}  // namespace usvtune
