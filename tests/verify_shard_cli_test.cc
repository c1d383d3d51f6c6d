// `usvtune verify --shard i/N` and `usvtune merge` through the real binary
// (docs/scale_out.md "Slurm: a job array"): N shards merged are the same
// bytes as one verify, for N = 1, 2, 3 and for more shards than draws
// (empty shards), with unstable draws (NaN metrics) among them; and every
// way a set of shards can be wrong exits 2 naming the file and the fault,
// writing nothing. Runs are short (T = 4 s, 7 draws).
#include <gtest/gtest.h>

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

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs";

// The paper scenario, shortened, with a b0 factor wide enough that some
// draws leave the error bound (4 of the 7): their steady metrics are NaN,
// which the shard file must carry through (JSON has no NaN).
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
  "sim": {"T": 4, "Ts": 0.01, "steady_start": 2, "error_bound": [0.3, 0.3, 0.1],
          "initial_state": [0, 10, 0.09999833334166665, 0.5, 0, 0]},
  "uncertainty": {
    "samples": 7, "seed": 4, "hull": "hull.json",
    "plant_scale": {"type": "uniform", "range": [0.05, 3]},
    "b0": {"type": "uniform", "range": [0.05, 3]}
  }
})");
}

class CliShard : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    WriteWork("verify.json", Config().dump(2));
    WriteWork("hull.json", Slurp(kConfigs + "/hull_paper.json"));
  }
  // Runs shards 0 … n−1 into s<n>_<i>/ and returns their directories.
  std::vector<std::string> Shards(int n, const std::string& extra = "") const {
    std::vector<std::string> dirs;
    for (int i = 0; i < n; ++i) {
      const std::string d = "s" + std::to_string(n) + "_" + std::to_string(i);
      const Result r = RunLine("verify -c verify.json --no-plots -q --shard " + std::to_string(i) +
                               "/" + std::to_string(n) + " --out " + d + extra);
      EXPECT_EQ(r.status, 0) << r.err;
      dirs.push_back(d);
    }
    return dirs;
  }
  Result Merge(const std::vector<std::string>& dirs, const std::string& out) const {
    std::vector<std::string> args = {"merge", "--no-plots", "-q", "--out", out};
    args.insert(args.end(), dirs.begin(), dirs.end());
    return Run(args);
  }
  // Every file of `a` and `b` (recursively) has the same bytes.
  void ExpectSameTree(const std::string& a, const std::string& b) const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(Work(a)))
      names.push_back(fs::relative(e.path(), Work(a)).string());
    std::size_t in_b = 0;
    for ([[maybe_unused]] const auto& e : fs::recursive_directory_iterator(Work(b))) ++in_b;
    EXPECT_EQ(names.size(), in_b);
    for (const std::string& n : names) {
      SCOPED_TRACE(n);
      EXPECT_EQ(Slurp(Work(a) / n), Slurp(Work(b) / n));
    }
  }
};

TEST_F(CliShard, MergedShardsAreTheSameBytesAsOneRun) {
  ASSERT_EQ(RunLine("verify -c verify.json --no-plots -q --out whole").status, 0);
  const json v = json::parse(Slurp(Work("whole/verify.json")));
  // Unstable draws are present (else the NaN path is not exercised).
  ASSERT_GT(v["p_stable"]["unstable"].get<long>(), 0);
  ASSERT_GT(v["p_stable"]["stable"].get<long>(), 0);
  // 9 shards of 7 draws: two of them empty.
  for (int n : {1, 2, 3, 9}) {
    SCOPED_TRACE(n);
    const std::string out = "merged" + std::to_string(n);
    std::vector<std::string> dirs = Shards(n);
    std::reverse(dirs.begin(), dirs.end());  // any order
    const Result r = Merge(dirs, out);
    ASSERT_EQ(r.status, 0) << r.err;
    ExpectSameTree("whole", out);
  }
  // A shard's own stdout names its block.
  const Result r = RunLine("verify -c verify.json --no-plots --shard 1/3 --out one");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("shard 1/3: draws 3 to 4 of 7"), std::string::npos) << r.out;
  // merge prints what verify prints.
  const Result whole = RunLine("verify -c verify.json --no-plots --out whole");
  const std::vector<std::string> dirs = Shards(3);
  const Result merged =
      RunLine("merge --no-plots --out again " + dirs[0] + " " + dirs[1] + " " + dirs[2]);
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_EQ(merged.out.substr(0, merged.out.find("wrote")),
            whole.out.substr(0, whole.out.find("wrote")));
}

// Each bad set: exit 2, the message names the file and the fault, and no
// output directory.
TEST_F(CliShard, WrongShardSetsExit2AndWriteNothing) {
  const std::vector<std::string> three = Shards(3);
  const std::vector<std::string> two = Shards(2);
  ASSERT_EQ(RunLine("verify -c verify.json --no-plots -q --shard 1/3 --samples 6 --out six").status,
            0);
  ASSERT_EQ(
      RunLine("verify -c verify.json --no-plots -q --shard 1/3 --variant LESO --out leso").status,
      0);
  WriteWork("bad.json", R"({"format": "usvtune-verify-shard-1", "config": "verify.json"})");
  struct Case {
    std::vector<std::string> dirs;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{three[0], three[2]}, "s3_0/verify_shard.json: shard 1/3 missing"},
      {{three[0], three[1], three[1], three[2]},
       "s3_1/verify_shard.json: shard 1/3 is given twice"},
      {{three[0], two[1], three[2]}, "s2_1/verify_shard.json: not a shard of the campaign"},
      {{three[0], "six", three[2]}, "six/verify_shard.json: not a shard of the campaign"},
      {{three[0], "leso", three[2]}, "leso/verify_shard.json: not a shard of the campaign"},
      {{three[0], "nowhere", three[2]}, "nowhere"},
      {{"bad.json"}, "bad.json: gains: expected a string"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expected);
    const Result r = Merge(c.dirs, "out");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(Work("out")));
  }
  // A config changed after the shards ran: its hash no longer matches.
  json changed = Config();
  changed["sim"]["T"] = 3;
  WriteWork("verify.json", changed.dump(2));
  const Result r = Merge(three, "out");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("verify.json: its files changed since the shards ran"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Work("out")));
}

TEST_F(CliShard, BadShardFlags) {
  for (const char* shard : {"3/3", "-1/3", "1/0", "1", "1/3x"}) {
    SCOPED_TRACE(shard);
    const Result r =
        RunLine(std::string("verify -c verify.json --no-plots -q --out o --shard ") + shard);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  }
  const Result r = RunLine("verify -c verify.json --no-plots -q --shard 0/2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--shard needs --out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("o")));
}

}  // namespace
}  // namespace usvtune
