// The input layer's adversarial classes through the real binary: each is
// a usage error (exit 2) with a message naming the place and the value,
// and nothing is written (docs/cli_reference.md). Two are acceptances: a
// CSV with a byte order mark, and a --set file name relative to the
// working directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs/";
const std::string kPaper = kConfigs + "paper.json";
const std::string kTunePaper = kConfigs + "tune_paper.json";

class CliInputDefects : public testing::CliTest {
 protected:
  // Runs `args`; expects exit 2, `message` in stderr and work/ unchanged.
  void ExpectRejected(const std::vector<std::string>& args, const std::string& message) {
    const std::vector<std::string> before = WorkFiles();
    const Result r = Run(args);
    EXPECT_EQ(r.status, 2) << args.back() << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(WorkFiles(), before) << args.back();
  }
  std::vector<std::string> Simulate(const std::string& config, std::vector<std::string> extra) {
    std::vector<std::string> a = {"simulate", "--config",  config,   "--out",
                                  "run.csv",  "--summary", "s.json", "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::vector<std::string> Tune(std::vector<std::string> extra) {
    std::vector<std::string> a = {"tune", "--config", kTunePaper, "--quiet", "--out", "t.json"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  // A log `identify` would accept but for its header.
  std::string Log(const std::string& header, int columns) {
    std::string s = header + "\n";
    for (int k = 0; k < 200; ++k) {
      s += std::to_string(0.1 * k);
      for (int c = 1; c < columns; ++c) s += ",0";
      s += "\n";
    }
    return s;
  }
};

TEST_F(CliInputDefects, BenchFlagsUseTheSharedChecks) {
  const std::string bench = kConfigs + "bench_paper.json";
  for (const char* threads : {"abc", "4294967297", "-1"})
    ExpectRejected({"bench", "-c", bench, "-o", "out", "--no-plots", "--threads", threads},
                   "must be a whole number of threads in [0, 1024]");
  ExpectRejected({"bench", "-c", bench, "-o", "out", "--no-plots", "--gains", ""}, "empty path");
  ExpectRejected({"bench", "-c", bench, "-o", "", "--no-plots"}, "empty path");
}

TEST_F(CliInputDefects, IntegerThatWouldWrapIsRejected) {
  ExpectRejected(Simulate(kPaper, {"--set", "sim.substeps=4294967297"}),
                 "sim.substeps: 4294967297 must be an integer in [1, 10000]");
  ExpectRejected(Tune({"--set", "tune.global.evaluations=4294967296"}),
                 "tune.global.evaluations: 4294967296 must be an integer in [0, 100000000]");
}

TEST_F(CliInputDefects, DeepNestingStopsAtTheLimit) {
  WriteWork("deep.json", std::string(100000, '['));
  ExpectRejected(Simulate("deep.json", {}),
                 "deep.json:1:65: invalid JSON: arrays and objects nested deeper than 64 levels");
}

TEST_F(CliInputDefects, NullArrayElementIsRejected) {
  ExpectRejected(Tune({"--set", R"(tune.variants=[null,"HESO",null])"}),
                 "tune.variants[0]: null is not allowed as an array element");
}

TEST_F(CliInputDefects, DuplicateLogColumnIsNamedWithBothPositions) {
  WriteWork("dup.csv", Log("t,x,y,psi,tau_x,tau_y,tau_n,x", 8));
  ExpectRejected({"identify", "--log", "dup.csv", "--out", "hull.json", "--quiet"},
                 "dup.csv:1: column name \"x\" appears twice in the header (columns 2 and 8)");
}

TEST_F(CliInputDefects, MalformedSetIsRejected) {
  ExpectRejected(Simulate(kPaper, {"--set", "disturbance[0.amplitude=1"}),
                 "--set disturbance[0.amplitude=1: '[' without ']'");
  ExpectRejected(Simulate(kPaper, {"--set", "disturbance[0]]]].amplitude=1"}),
                 "--set disturbance[0]]]].amplitude=1: ']' without '['");
  ExpectRejected(Simulate(kPaper, {"--set", R"(sim={"T":50,"T":20})"}),
                 R"(--set sim={"T":50,"T":20}: sim.T: duplicate key "T")");
}

TEST_F(CliInputDefects, CostWeightThatOverflowsIsRejected) {
  ExpectRejected(Tune({"--set", "tune.Q=1e308"}),
                 "tune.Q: 1e+308 must be <= 1e12 (a larger weight overflows the cost)");
}

TEST_F(CliInputDefects, DirectoryLogAndControlCharacterKey) {
  fs::create_directory(Work("logs"));
  ExpectRejected({"identify", "--log", "logs", "--out", "hull.json", "--quiet"},
                 "logs: is a directory, not a CSV file");
  // The part after the NUL used to be cut off.
  WriteWork("nul.json", R"({"sim": {"T\u0000x": 1}})");
  ExpectRejected(Simulate("nul.json", {}), R"(unknown key "T\u0000x" in sim (valid keys: T,)");
}

TEST_F(CliInputDefects, CsvWithAByteOrderMarkIsAccepted) {
  WriteWork("in.csv", "\xEF\xBB\xBFt,tau_x,tau_y,tau_n\n0,1,0,0\n1,1,0,0\n");
  WriteWork("open.json", R"({"controller": {"type": "open_loop", "input_csv": "in.csv"},
                            "sim": {"T": 1}})");
  const Result r = Run(Simulate("open.json", {}));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Work("run.csv")));
}

TEST_F(CliInputDefects, SetFileNamesResolveAgainstTheWorkingDirectory) {
  fs::create_directory(Work("conf"));
  WriteWork("conf/c.json", R"({"vessel": {"params_file": "none.json"}, "sim": {"T": 1}})");
  WriteWork("hull.json", R"({"params": {"m11": 30}})");
  // hull.json is in work/, where the command runs, not in conf/.
  const Result r = Run(Simulate("conf/c.json", {"--set", "vessel.params_file=hull.json"}));
  EXPECT_EQ(r.status, 0) << r.err;
  fs::remove(Work("run.csv"));
  fs::remove(Work("s.json"));
  ExpectRejected(Simulate("conf/c.json", {"--set", "vessel.params_file=missing.json"}),
                 "vessel.params_file: " + (dir_ / "work" / "missing.json").string() +
                     ": cannot open the hull file: No such file or directory");
}

}  // namespace
}  // namespace usvtune
