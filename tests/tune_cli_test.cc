// `usvtune tune` through the real binary: config errors exit 2 and write
// nothing; a short tune writes the results and a best_config that
// `usvtune simulate` runs; SIGINT leaves a valid file with the best-so-far
// and exits 130. Horizons are short (T = 10 s) and budgets small.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kTunePaper = std::string(USVTUNE_SOURCE_DIR) + "/configs/tune_paper.json";
const std::string kTuneRobust = std::string(USVTUNE_SOURCE_DIR) + "/configs/tune_robust.json";

using testing::Slurp;
using Result = testing::CliResult;

class CliTune : public testing::CliTest {
 protected:
  // A tune with a budget that would take minutes, stopped by `sig` once
  // its first progress line is on stderr (the search is under way),
  // writing its results to work/tuned.json when `with_out`.
  Result InterruptedTune(int sig, bool with_out) {
    std::vector<std::string> args = {"tune",       "--config", kTunePaper,
                                     "--variants", "LESO",     "--set",
                                     "sim.T=20",   "--set",    "tune.global.evaluations=1000000"};
    if (with_out) args.insert(args.end(), {"--out", "tuned.json"});
    const pid_t pid = Spawn(args);
    EXPECT_GT(pid, 0);
    if (pid <= 0) return {};
    const bool started =
        WaitUntil([&] { return StderrSoFar().find(" evals") != std::string::npos; });
    EXPECT_TRUE(started) << StderrSoFar();
    EXPECT_EQ(::kill(pid, sig), 0);
    return Wait(pid);
  }
};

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
      // The PID's derivative-filter box (equations.md §15).
      {{"--variants", "PID", "--set", "tune.bounds.omegaf=[100, 10]"},
       "tune.bounds.omegaf: [100, 10]: lower bound must be < upper bound"},
      {{"--variants", "PID", "--set", "tune.bounds.omegaf=[0, 10]"}, "tune.bounds.omegaf"},
      {{"--variants", "PID", "--set", "tune.bounds.omegaf=[-5, 10]"}, "tune.bounds.omegaf"},
      {{"--variants", "LESO,PIDD"}, "did you mean \"PID\""},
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

void ExpectBestSoFar(const json& doc) {
  EXPECT_TRUE(doc["interrupted"].get<bool>());
  ASSERT_GE(doc["variants"].size(), 1u);
  const json& v = doc["variants"].back();
  EXPECT_EQ(v["status"], "interrupted");
  EXPECT_GT(v["evaluations"].get<long>(), 1);
  EXPECT_TRUE(std::isfinite(v["cost"].get<double>()));
  EXPECT_LE(v["cost"].get<double>(), v["default_cost"].get<double>());
  EXPECT_TRUE(doc.contains("best_config"));
}

TEST_F(CliTune, SigintWritesTheBestSoFarAndExits130) {
  const Result r = InterruptedTune(SIGINT, true);
  EXPECT_EQ(r.status, 130) << r.err;
  ASSERT_TRUE(fs::exists(Work("tuned.json")));
  ExpectBestSoFar(json::parse(Slurp(Work("tuned.json"))));
  EXPECT_NE(r.err.find("interrupted by SIGINT; wrote the best gains so far to tuned.json"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{"tuned.json"});  // no temporary left
}

// SIGTERM and SIGHUP (a closed terminal, a `kill`) stop the search as
// SIGINT does: the best point kept, 128 + the signal, no temporary.
TEST_F(CliTune, SigtermAndSighupKeepTheBestSoFar) {
  for (const int sig : {SIGTERM, SIGHUP}) {
    const Result r = InterruptedTune(sig, true);
    EXPECT_EQ(r.status, 128 + sig) << r.err;
    ASSERT_TRUE(fs::exists(Work("tuned.json"))) << sig;
    ExpectBestSoFar(json::parse(Slurp(Work("tuned.json"))));
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{"tuned.json"}) << sig;
    fs::remove(Work("tuned.json"));
  }
}

// Without --out nothing is written: the message must not claim otherwise.
TEST_F(CliTune, InterruptedWithoutOutSaysNothingWasWritten) {
  const Result r = InterruptedTune(SIGINT, false);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_EQ(r.err.find("wrote"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no --out: nothing written"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("LESO"), std::string::npos) << r.out;  // the table still shows them
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{});
}

// -o over the config (in any spelling) exits 2 at once: the config intact.
TEST_F(CliTune, OutputOverTheConfigExitsTwo) {
  const std::string text = Slurp(kTunePaper);
  WriteWork("t.json", text);
  fs::create_symlink("t.json", Work("link.json"));
  for (const char* out : {"t.json", "./t.json", "link.json", "../work/t.json"}) {
    const Result c = Run({"tune", "--config", "t.json", "--quiet", "--out", out});
    EXPECT_EQ(c.status, 2) << out << c.err;
    EXPECT_NE(c.err.find(std::string("--out ") + out + " is the config file (t.json)"),
              std::string::npos)
        << c.err;
    EXPECT_EQ(Slurp(Work("t.json")), text) << out;
  }
  EXPECT_EQ(WorkFiles(), (std::vector<std::string>{"link.json", "t.json"}));
}

// A config path JSON cannot hold: exit 2 before the tune, not exit 1 after.
TEST_F(CliTune, NonUtf8ConfigPathIsRejectedBeforeTheTune) {
  fs::copy_file(kTunePaper, Work("\xFF.json"));
  const Result r = Run({"tune", "--config", "\xFF.json", "--quiet", "--out", "t.json"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the config file path \"\\xFF.json\" is not valid UTF-8"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");  // no table: nothing was tuned
  EXPECT_FALSE(fs::exists(Work("t.json")));
}

// Bad flag values: short messages naming the value, exit 2, nothing run.
TEST_F(CliTune, BadFlagValuesExitTwo) {
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {{"--max-time", "-1"}, "--max-time: \"-1\" must be a finite number of seconds >= 0"},
      {{"--max-time", "nan"}, "--max-time: \"nan\" must be a finite number of seconds >= 0"},
      {{"--max-time", "abc"}, "--max-time: \"abc\""},
      {{"--out", ""}, "--out: empty path"},
      {{"--variants", ""}, "--variants: empty list"},
      {{"--variants", "LESO,HESO,LESO"}, "--variants: \"LESO\" is listed twice"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"tune", "--config", kTunePaper};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = Run(args);
    EXPECT_EQ(r.status, 2) << c.args.back();
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_LT(r.err.size(), 200u) << r.err;  // no 309-digit DBL_MAX
    EXPECT_EQ(r.out, "");
  }
}

// GESO at the shipped gains leaves the bounds from the paper's start: its
// max_steady_error is undefined, nan in the table and null in the JSON,
// not the 0 of a perfect run.
TEST_F(CliTune, UnstableVariantHasNoMaxSteadyError) {
  // Without actuator limits GESO at the start gains leaves the error bound
  // from the 10 m offset (tests/paper_closed_loop_test.cc); the shipped
  // limits keep it stable, so they are taken off here.
  const Result r =
      Run({"tune", "--config", kTunePaper, "--quiet", "--variants", "GESO", "--set", "sim.T=10",
           "--set", "tune.global.evaluations=0", "--set", "tune.local.evaluations=0", "--set",
           "controller.tau_max=null", "--set", "controller.tau_rate_max=null", "--out", "t.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json v = json::parse(Slurp(Work("t.json")))["variants"][0];
  EXPECT_FALSE(v["stable"].get<bool>());
  for (const char* ch : {"x", "y", "psi"})
    EXPECT_TRUE(v["channels"][ch]["max_steady_error"].is_null()) << v["channels"].dump();
  std::istringstream lines(r.out);
  bool found = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("GESO ", 0) != 0) continue;
    found = true;
    std::istringstream cells(line);
    std::vector<std::string> c;
    for (std::string w; cells >> w;) c.push_back(w);
    ASSERT_EQ(c.size(), 11u) << line;  // variant, 3 gains, cost, default, 3 maxe, evals, status
    EXPECT_EQ(c[6], "nan") << line;
    EXPECT_EQ(c[7], "nan") << line;
    EXPECT_EQ(c[8], "nan") << line;
    EXPECT_EQ(c[10], "UNSTABLE") << line;
  }
  EXPECT_TRUE(found) << r.out;
}

TEST_F(CliTune, RobustConfigLoadsNineScenarios) {
  // Validation only: zero budgets evaluate the start point once.
  const Result r =
      Run({"tune", "--config", kTuneRobust, "--quiet", "--variants", "LESO", "--set", "sim.T=2",
           "--set", "tune.global.evaluations=0", "--set", "tune.local.evaluations=0"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("9 scenarios"), std::string::npos) << r.out;
}

// --out t.json also writes t_config.json, the best_config: simulate runs it
// and its summary is the tuned run's, metric for metric.
TEST_F(CliTune, ConfigOutRunsTheTunedRun) {
  const Result r = Run(Short({"--variants", "LESO,HESO", "--out", "t.json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const json doc = json::parse(Slurp(Work("t.json")));
  const json cfg = json::parse(Slurp(Work("t_config.json")));
  EXPECT_EQ(cfg, doc["best_config"]);
  const Result sim = Run({"simulate", "-c", "t_config.json", "-q", "--summary", "s.json"});
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json summary = json::parse(Slurp(Work("s.json")));
  json tuned;
  for (const json& v : doc["variants"])
    if (v["observer"] == doc["best"]["observer"]) tuned = v;
  ASSERT_FALSE(tuned.is_null());
  // The same scenario and gains through the same simulator: equal to
  // rounding in the JSON text (17 significant digits).
  for (const char* ch : {"x", "y", "psi"})
    for (const auto& [key, value] : tuned["channels"][ch].items()) {
      if (!value.is_number()) continue;
      const double a = value.get<double>(), b = summary["channels"][ch][key].get<double>();
      EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(a))) << ch << "." << key;
    }
}

TEST_F(CliTune, ExplicitConfigOutAndItsClashes) {
  const Result r = Run(Short({"--variants", "LESO", "--config-out", "c.json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{"c.json"});  // no --out: only the config
  EXPECT_EQ(json::parse(Slurp(Work("c.json")))["controller"]["observer"], "LESO");
  fs::remove(Work("c.json"));
  const std::string text = Slurp(kTunePaper);
  WriteWork("p.json", text);
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {{"--config", "p.json", "--config-out", "p.json"}, "--config-out p.json is the config file"},
      {{"--config", "p.json", "--out", "p_config.json.x", "--config-out", "p_config.json.x"},
       "--out and --config-out name the same file"},
      {{"--config", "p.json", "--out", "x.json", "--config-out", "./p.json"},
       "--config-out ./p.json is the config file"},
      {{"--config", "p.json", "--config-out", ""}, "--config-out: empty path"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"tune",    "--quiet", "--set",
                                     "sim.T=2", "--set",   "tune.global.evaluations=0"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result e = Run(args);
    EXPECT_EQ(e.status, 2) << c.expect << e.err;
    EXPECT_NE(e.err.find(c.expect), std::string::npos) << e.err;
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{"p.json"}) << c.expect;
    EXPECT_EQ(Slurp(Work("p.json")), text);
  }
}

TEST_F(CliTune, BadConstraintsExit2) {
  struct Case {
    std::string set, expect;
  } cases[] = {
      {"tune.constraints.min_phase_margin_deg=200",
       "tune.constraints.min_phase_margin_deg: 200 must be < 180"},
      {"tune.constraints.min_gain_margin_db=-1", "tune.constraints.min_gain_margin_db: -1"},
      {"tune.constraints.min_phase_margin=30", "did you mean \"min_phase_margin_deg\""},
      {"tune.constraints=30", "tune.constraints"},
  };
  for (const Case& c : cases) {
    const Result r = Run(Short({"--set", c.set, "--out", "t.json"}));
    EXPECT_EQ(r.status, 2) << c.set << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(WorkFiles(), std::vector<std::string>{}) << c.set;
  }
}

// The margins per channel in the JSON, their minimum in the table, and a
// constraint that the tune meets.
TEST_F(CliTune, MarginsAndConstraintsAreReported) {
  const Result r =
      Run(Short({"--variants", "LESO", "--set", "tune.constraints.min_phase_margin_deg=45", "--set",
                 "tune.constraints.min_gain_margin_db=6", "--out", "t.json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const json doc = json::parse(Slurp(Work("t.json")));
  EXPECT_EQ(doc["tune"]["constraints"]["min_phase_margin_deg"], 45.0);
  const json& v = doc["variants"][0];
  double pm = INFINITY;
  for (const char* ch : {"x", "y", "psi"}) {
    const json& m = v["margins"][ch];
    EXPECT_TRUE(m["closed_loop_stable"].get<bool>());
    pm = std::min(pm, m["phase_margin_deg"].get<double>());
    EXPECT_GE(m["gain_margin_db"].get<double>(), 6.0) << ch;
    EXPECT_LE(m["gain_reduction_margin_db"].get<double>(), -6.0) << ch;
  }
  EXPECT_GE(pm, 45.0);
  EXPECT_TRUE(v["constraints_met"].get<bool>());
  EXPECT_NE(r.out.find("loop margins at the tuned gains"), std::string::npos) << r.out;
  char cell[32];
  std::snprintf(cell, sizeof(cell), "%8.3g", pm);
  EXPECT_NE(r.out.find(std::string("  LESO    ") + cell), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" met"), std::string::npos) << r.out;
}

// A box whose ωc bound lies below what the cost wants: the tuned ωc ends
// on it, marked in the table, listed in the JSON and warned about; ω0,
// interior, is not.
TEST_F(CliTune, GainOnItsBoundIsFlagged) {
  const Result r = Run(
      Short({"--variants", "LESO", "--set", "tune.bounds.omegac=[0.1, 0.3]", "--out", "t.json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const json v = json::parse(Slurp(Work("t.json")))["variants"][0];
  EXPECT_EQ(v["on_bound"], json::array({"omegac (upper)"})) << v["on_bound"];
  EXPECT_NE(r.err.find("warning: LESO omegac = 0.3 is on its upper search bound [0.1, 0.3]; "
                       "widen tune.bounds.omegac"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find(" 0.3* "), std::string::npos) << r.out;
  // The history starts at the start point and ends at the reported cost.
  const json& h = v["history"];
  ASSERT_GE(h.size(), 1u);
  EXPECT_EQ(h[0][0].get<long>(), 1);
  EXPECT_EQ(h.back()[1].get<double>(), v["cost"].get<double>());
  for (std::size_t k = 1; k < h.size(); ++k) {
    EXPECT_GT(h[k][0].get<long>(), h[k - 1][0].get<long>());
    EXPECT_LT(h[k][1].get<double>(), h[k - 1][1].get<double>());
  }
}

// The default box holds the paper's optimum for LESO: nothing flagged.
TEST_F(CliTune, InteriorGainsAreNotFlagged) {
  const Result r = Run(Short({"--variants", "LESO", "--out", "t.json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const json v = json::parse(Slurp(Work("t.json")))["variants"][0];
  EXPECT_TRUE(v["on_bound"].empty()) << v["on_bound"] << v["gains"];
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

// The same seed gives the same history for any thread count.
TEST_F(CliTune, HistoryIsTheSameForAnyThreadCount) {
  std::vector<json> h;
  for (const char* threads : {"tune.threads=1", "tune.threads=3"}) {
    const Result r =
        Run({"tune", "--config", kTuneRobust, "--quiet", "--variants", "NLESO", "--set", "sim.T=2",
             "--set", "tune.global.evaluations=12", "--set", "tune.local.evaluations=6", "--set",
             "tune.global.algorithm=GN_CRS2_LM", "--set", threads, "--out", "t.json"});
    ASSERT_EQ(r.status, 0) << r.err;
    h.push_back(json::parse(Slurp(Work("t.json")))["variants"][0]["history"]);
  }
  EXPECT_EQ(h[0], h[1]);
}

}  // namespace
}  // namespace usvtune
