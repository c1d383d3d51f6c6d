// `usvtune tune` through the real binary: config errors exit 2 and write
// nothing; a short tune writes the results and a best_config that
// `usvtune simulate` runs; SIGINT leaves a valid file with the best-so-far
// and exits 130. Horizons are short (T = 10 s) and budgets small.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kTunePaper = std::string(USVTUNE_SOURCE_DIR) + "/configs/tune_paper.json";
const std::string kTuneRobust = std::string(USVTUNE_SOURCE_DIR) + "/configs/tune_robust.json";

class CliTune : public testing::CliTest {};

using testing::Slurp;
using Result = testing::CliResult;

std::vector<std::string> Short(std::vector<std::string> extra) {
  std::vector<std::string> a = {"tune",     "--config",
                                kTunePaper, "--quiet",
                                "--set",    "sim.T=10",
                                "--set",    "tune.global.evaluations=16",
                                "--set",    "tune.local.evaluations=6"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST_F(CliTune, ConfigErrorsExit2AndWriteNothing) {
  const std::string out = (dir_ / "tuned.json").string();
  struct Case {
    std::vector<std::string> args;
    std::string expect;  // in stderr
  } cases[] = {
      {{"--set", "tune.global.algorithm=GN_NOPE"}, "tune.global.algorithm"},
      {{"--set", "tune.global.algorithm=GN_NOPE"}, "GN_DIRECT_L"},  // lists the valid ones
      {{"--set", "tune.local.algorithm=LN_BOBYQ"}, "did you mean \"LN_BOBYQA\""},
      {{"--set", "tune.bounds.omega0=[10, 5]"}, "lower bound must be < upper bound"},
      {{"--set", "tune.bounds.omegac=[2, 2]"}, "tune.bounds.omegac"},
      {{"--set", "tune.weights.effort=-1"}, "tune.weights.effort: -1 must be >= 0"},
      {{"--set", "tune.critrion=ISE"}, "did you mean \"criterion\""},
      {{"--set", "tune.scenarios=[{\"name\": \"a\", \"set\": [\"sim.T=-1\"]}]"}, "sim.T"},
      {{"--variants", "LESO,HES"}, "HES"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = Short({"--out", out});
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = Run(args);
    EXPECT_EQ(r.status, 2) << c.args.back() << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << "stderr: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args.back();
  }
}

TEST_F(CliTune, WritesResultsAndARunnableBestConfig) {
  const std::string out = (dir_ / "tuned.json").string();
  const Result r = Run(Short({"--variants", "LESO,HESO", "--out", out}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("LESO"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("maxe_psi"), std::string::npos) << r.out;
  const json doc = json::parse(Slurp(out));
  ASSERT_EQ(doc["variants"].size(), 2u);
  EXPECT_FALSE(doc["interrupted"].get<bool>());
  for (const json& v : doc["variants"]) {
    EXPECT_LE(v["cost"].get<double>(), v["default_cost"].get<double>()) << v.dump();
    EXPECT_TRUE(v["stable"].get<bool>());
    EXPECT_EQ(v["gains"]["omega0"].size(), 3u);
    EXPECT_LE(v["evaluations"].get<long>(), 1 + 16 + 6);
    EXPECT_TRUE(v["channels"]["psi"].contains("max_steady_error"));
    EXPECT_TRUE(v.contains("nlopt_result"));
  }
  EXPECT_TRUE(doc["variants"][1]["gains"].contains("omegad"));
  // The best config runs as is.
  const std::string best = (dir_ / "best.json").string();
  std::ofstream(best) << doc["best_config"].dump(2);
  EXPECT_EQ(doc["best_config"]["controller"]["observer"], doc["best"]["observer"]);
  const Result sim = Run({"simulate", "--config", best, "--quiet"});
  EXPECT_EQ(sim.status, 0) << sim.err;
}

TEST_F(CliTune, SameSeedSameGains) {
  const std::string a = (dir_ / "a.json").string(), b = (dir_ / "b.json").string();
  const std::vector<std::string> crs = {
      "--variants", "NLESO", "--set", "tune.global.algorithm=GN_CRS2_LM", "--set", "tune.seed=5"};
  std::vector<std::string> args = Short(crs);
  args.insert(args.end(), {"--out", a});
  ASSERT_EQ(Run(args).status, 0);
  args.back() = b;
  ASSERT_EQ(Run(args).status, 0);
  EXPECT_EQ(json::parse(Slurp(a))["variants"][0]["gains"],
            json::parse(Slurp(b))["variants"][0]["gains"]);
}

TEST_F(CliTune, SigintWritesTheBestSoFarAndExits130) {
  const std::string out = (dir_ / "tuned.json").string();
  // A budget that would take minutes; stopped after a moment.
  const pid_t pid = Spawn({"tune", "--config", kTunePaper, "--quiet", "--set",
                           "tune.global.evaluations=1000000", "--set", "sim.T=20", "--out", out});
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const Result r = Wait(pid);
  EXPECT_EQ(r.status, 130) << r.err;
  ASSERT_TRUE(fs::exists(out));
  const json doc = json::parse(Slurp(out));
  EXPECT_TRUE(doc["interrupted"].get<bool>());
  ASSERT_GE(doc["variants"].size(), 1u);
  const json& v = doc["variants"].back();
  EXPECT_EQ(v["status"], "interrupted");
  EXPECT_GT(v["evaluations"].get<long>(), 1);
  EXPECT_TRUE(std::isfinite(v["cost"].get<double>()));
  EXPECT_LE(v["cost"].get<double>(), v["default_cost"].get<double>());
  EXPECT_TRUE(doc.contains("best_config"));
}

TEST_F(CliTune, RobustConfigLoadsNineScenarios) {
  // Validation only: zero budgets evaluate the start point once.
  const Result r =
      Run({"tune", "--config", kTuneRobust, "--quiet", "--variants", "LESO", "--set", "sim.T=2",
           "--set", "tune.global.evaluations=0", "--set", "tune.local.evaluations=0"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("9 scenarios"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace usvtune
