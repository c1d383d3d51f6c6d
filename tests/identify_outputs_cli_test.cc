// `usvtune identify` and its outputs: an --out that names an input (a log,
// the config) is a usage error that leaves the input intact; a log path
// that hull.json cannot hold (not UTF-8) is rejected before the fit; a
// signal during the fit removes the temporary and exits 128 + the signal.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs/";

class CliIdentifyOutputs : public testing::CliTest {};

TEST_F(CliIdentifyOutputs, OutputOverAnInputExitsTwoAndKeepsTheInput) {
  MakeExperimentLog("exp.csv");
  MakeExperimentLog("b.csv");
  fs::copy_file(kConfigs + "ident_cybership2.json", Work("ident.json"));
  fs::create_symlink("exp.csv", Work("link.csv"));
  const std::string log = Slurp(Work("exp.csv")), config = Slurp(Work("ident.json"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--log exp.csv -o exp.csv", "--out exp.csv is the log file (exp.csv)"},
      {"--log exp.csv -o ./exp.csv", "--out ./exp.csv is the log file (exp.csv)"},
      {"--log exp.csv -o link.csv", "--out link.csv is the log file (exp.csv)"},
      {"--log link.csv -o ../work/exp.csv", "is the log file (link.csv)"},
      {"--log exp.csv --log b.csv -o b.csv", "--out b.csv is the log file (b.csv)"},
      {"--log exp.csv -c ident.json -o ident.json", "--out ident.json is the config file"},
  };
  const std::vector<std::string> before = WorkFiles();
  for (const auto& [args, message] : cases) {
    const Result r = RunLine("identify " + args + " -q");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find("it would be overwritten"), std::string::npos) << r.err;
    EXPECT_EQ(WorkFiles(), before) << args;
  }
  EXPECT_EQ(Slurp(Work("exp.csv")), log);
  EXPECT_EQ(Slurp(Work("ident.json")), config);
}

TEST_F(CliIdentifyOutputs, EmptyOutOrConfigPathIsAUsageError) {
  MakeExperimentLog("exp.csv");
  for (const char* flag : {"--out", "--config"}) {
    const Result r = Run({"identify", "--log", "exp.csv", flag, ""});
    EXPECT_EQ(r.status, 2) << flag;
    EXPECT_NE(r.err.find(std::string(flag) + ": empty path"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

// hull.json records the log paths: one that is not UTF-8 is rejected
// before the fit (it would fail at the write, after it). Without --out the
// same log identifies.
TEST_F(CliIdentifyOutputs, NonUtf8LogPathIsRejectedBeforeTheFit) {
  MakeExperimentLog("\xFF.csv");
  const Result r = Run({"identify", "--log", "\xFF.csv", "--out", "hull.json"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the log file \"\\xFF.csv\" is not valid UTF-8"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(Work("hull.json")));
  EXPECT_EQ(Run({"identify", "--log", "\xFF.csv", "-q"}).status, 0);
}

// A fit of a long log forced to its iteration limit, stopped by a signal
// once its hull.json temporary exists (the fit has begun).
TEST_F(CliIdentifyOutputs, SignalsRemoveTheTemporaryAndExit128PlusSignal) {
  MakeExperimentLog("exp.csv", 1000);
  for (const int sig : {SIGTERM, SIGINT}) {
    const pid_t pid =
        Spawn({"identify", "--log", "exp.csv", "--config", kConfigs + "ident_cybership2.json",
               "--out", "hull.json", "-q", "--set", "solver.max_iterations=100000", "--set",
               "solver.function_tolerance=1e-300", "--set", "solver.parameter_tolerance=1e-300",
               "--set", "solver.gradient_tolerance=1e-300"});
    ASSERT_GT(pid, 0);
    // This process's temporary: a leftover of the previous signal must not
    // count as this fit having begun.
    const std::string prefix = ".hull.json.tmp-" + std::to_string(pid) + "-";
    EXPECT_TRUE(WaitUntil([&] {
      for (const std::string& t : Temporaries(dir_ / "work"))
        if (t.rfind(prefix, 0) == 0) return true;
      return false;
    }));
    ASSERT_EQ(::kill(pid, sig), 0);
    const Result r = Wait(pid);
    EXPECT_EQ(r.status, 128 + sig) << r.err;
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{"exp.csv"}) << "signal " << sig;
  }
}

}  // namespace
}  // namespace usvtune
