// `usvtune export` and `usvtune replay` end to end: every format is
// written from a config and from a tune results file; a bad input (a gains
// file of the wrong kind, a controller file of the wrong kind or version, a
// variant the file lacks, an unknown format, a missing --out) exits 2 with
// a message naming it and writes nothing; and replaying a `simulate` log
// reproduces its τ and f̂.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "io/export/controller_file_reader.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;

const std::string kPaperJson = std::string(USVTUNE_SOURCE_DIR) + "/configs/paper.json";

class CliExport : public testing::CliTest {
 protected:
  // A tune results file with HESO and GESO entries, HESO best, the paper
  // config as its best_config: the keys `usvtune tune --out` writes that
  // export reads.
  void WriteTuned() const {
    WriteWork("tuned.json", R"({"variants": [
        {"observer": "HESO", "gains": {"omega0": [12, 13, 14], "omegac": [2.5, 2.5, 3], "omegad": [1, 1, 1]}},
        {"observer": "GESO", "gains": {"omega0": 11, "omegac": 1.5}}],
      "best": {"observer": "HESO", "cost": 1},
      "best_config": )" + testing::Slurp(kPaperJson) +
                                "}");
  }
  void ExpectUsageErrorNothingWritten(const testing::CliResult& r, const std::string& message) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(Work("out.txt")));
    EXPECT_TRUE(Temporaries(Work("")).empty());
  }
};

TEST_F(CliExport, WritesEveryFormatFromAConfig) {
  for (const char* f : {"json", "c-header", "ros2-yaml", "matlab"}) {
    const testing::CliResult r =
        Run({"export", "--config", kPaperJson, "--format", f, "--out", std::string("o.") + f});
    ASSERT_EQ(r.status, 0) << f << ": " << r.err;
    EXPECT_GT(fs::file_size(Work(std::string("o.") + f)), 500u) << f;
  }
  // Same input, same bytes.
  ASSERT_EQ(
      Run({"export", "--config", kPaperJson, "--format", "json", "--out", "again.json"}).status, 0);
  EXPECT_EQ(testing::Slurp(Work("o.json")), testing::Slurp(Work("again.json")));
}

TEST_F(CliExport, ExportsTheChosenVariantOfATunedFile) {
  WriteTuned();
  ASSERT_EQ(
      Run({"export", "--gains", "tuned.json", "--format", "json", "--out", "best.json"}).status, 0);
  ASSERT_EQ(Run({"export", "--gains", "tuned.json", "--variant", "GESO", "--set",
                 "controller.observer_form=predictive", "--format", "json", "--out", "geso.json"})
                .status,
            0);
  const ControllerFile best = LoadControllerFile(Work("best.json").string());
  const ControllerFile geso = LoadControllerFile(Work("geso.json").string());
  EXPECT_EQ(best.variant, "HESO");
  EXPECT_EQ(geso.variant, "GESO");
  // Kp = ωc² exactly for the binary fractions used here (eq. (21)).
  EXPECT_EQ(best.params.channel[2].kp, 9.0);
  EXPECT_EQ(geso.params.channel[0].kp, 2.25);
  EXPECT_EQ(geso.params.channel[0].observer.form, runtime::ObserverForm::kPredictive);
  EXPECT_EQ(best.params.channel[0].observer.form, runtime::ObserverForm::kCurrent);
}

TEST_F(CliExport, WritesTheHullCoefficientsWithTheirSigns) {
  WriteWork("hull.json", R"({"params": {"m11": 25.5, "m22": 33.75, "m33": 6.0, "Xu": 2.0,
      "Yv": 60.0, "Nr": 6.0, "Xuu": 1.5, "Yvv": 3.0, "Nrr": 0.5}, "std": {}})");
  testing::CliResult r = Run({"export", "--config", kPaperJson, "--hull", "hull.json", "--format",
                              "json", "--out", "out.txt"});
  ExpectUsageErrorNothingWritten(r, "give --rigid-mass and --rigid-inertia");
  r = Run({"export", "--config", kPaperJson, "--hull", "hull.json", "--rigid-mass", "20",
           "--rigid-inertia", "4", "--format", "ros2-yaml", "--out", "h.yaml"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string yaml = testing::Slurp(Work("h.yaml"));
  // Added mass m11 − m_rb, m22 − m_rb, m33 − I_z; damping as identified,
  // all positive (the VRX plugin applies the minus sign).
  for (const char* line :
       {"hull.vrx.xDotU: 5.5", "hull.vrx.yDotV: 13.75", "hull.vrx.nDotR: 2.0", "hull.vrx.xU: 2.0",
        "hull.vrx.xUU: 1.5", "hull.vrx.yV: 60.0", "hull.vrx.yVV: 3.0", "hull.vrx.nR: 6.0",
        "hull.vrx.nRR: 0.5", "hull.fossen.M: [25.5, 33.75, 6.0]"})
    EXPECT_NE(yaml.find(line), std::string::npos) << line << "\n" << yaml;
  // Every coefficient must be there (a params_file may be partial; an export
  // must not fill a hull from a preset).
  WriteWork("partial.json", R"({"params": {"m11": 25.5}})");
  ExpectUsageErrorNothingWritten(
      Run({"export", "--config", kPaperJson, "--hull", "partial.json", "--rigid-mass", "20",
           "--rigid-inertia", "4", "--format", "json", "--out", "out.txt"}),
      "partial.json: params: missing required key \"m22\"");
}

TEST_F(CliExport, BadInputsExit2AndWriteNothing) {
  WriteTuned();
  ExpectUsageErrorNothingWritten(Run({"export", "--gains", "tuned.json", "--variant", "NHESO",
                                      "--format", "json", "--out", "out.txt"}),
                                 "tuned.json: variants: holds no NHESO (--variant NHESO)");
  ExpectUsageErrorNothingWritten(
      Run({"export", "--config", kPaperJson, "--format", "yaml", "--out", "out.txt"}),
      "--format yaml: unknown format; expected json, c-header, ros2-yaml or matlab");
  ExpectUsageErrorNothingWritten(Run({"export", "--config", kPaperJson, "--format", "json"}),
                                 "--out is required");
  // A controller file (or a config) given as --gains is not a tune results file.
  ASSERT_EQ(Run({"export", "--config", kPaperJson, "--format", "json", "--out", "ctl.json"}).status,
            0);
  ExpectUsageErrorNothingWritten(
      Run({"export", "--gains", "ctl.json", "--format", "json", "--out", "out.txt"}),
      "ctl.json: kind: \"usvtune.controller\": --gains expects the results file of usvtune tune");
  ExpectUsageErrorNothingWritten(
      Run({"export", "--gains", kPaperJson, "--format", "json", "--out", "out.txt"}), "variants");
  // A tune results file of another kind or a later version (SPEC-less: the
  // file's own "kind"/"version" fields, io/tuning/tune_results_writer.h).
  std::string tuned = testing::Slurp(Work("tuned.json"));
  WriteWork("kind.json", "{\"kind\": \"usvtune.bench\", " + tuned.substr(1));
  ExpectUsageErrorNothingWritten(
      Run({"export", "--gains", "kind.json", "--format", "json", "--out", "out.txt"}),
      "kind.json: kind: \"usvtune.bench\": --gains expects the results file of usvtune tune");
  WriteWork("later.json",
            "{\"kind\": \"usvtune.tune_results\", \"version\": 2, " + tuned.substr(1));
  ExpectUsageErrorNothingWritten(
      Run({"export", "--gains", "later.json", "--format", "json", "--out", "out.txt"}),
      "later.json: version: 2: this usvtune reads tune results of version 1");
  WriteWork("v1.json", "{\"kind\": \"usvtune.tune_results\", \"version\": 1, " + tuned.substr(1));
  EXPECT_EQ(Run({"export", "--gains", "v1.json", "--format", "json", "--out", "v1.out"}).status, 0);
  // Replay of a controller file of the wrong kind or version.
  std::string text = testing::Slurp(Work("ctl.json"));
  WriteWork("v2.json",
            std::string(text).replace(text.find("\"version\": 1"), 12, "\"version\": 2"));
  WriteWork("log.csv", "t,x_meas,y_meas,psi_meas,xd,yd,psid\n0,0,0,0,0,0,0\n");
  ExpectUsageErrorNothingWritten(
      Run({"replay", "--controller", "v2.json", "--log", "log.csv", "--out", "out.txt"}),
      "v2.json: version: 2: this usvtune reads controller files of version 1");
  ExpectUsageErrorNothingWritten(
      Run({"replay", "--controller", "tuned.json", "--log", "log.csv", "--out", "out.txt"}),
      "tuned.json: kind: missing: expected \"usvtune.controller\"");
  // Without derivative columns the controller file alone has no reference.
  ExpectUsageErrorNothingWritten(
      Run({"replay", "--controller", "ctl.json", "--log", "log.csv", "--out", "out.txt"}),
      "log.csv: has no reference derivative columns");
  ExpectUsageErrorNothingWritten(
      Run({"replay", "--config", kPaperJson, "--log", "tuned.json", "--out", "out.txt"}),
      "tuned.json");
}

// simulate's log replayed on its own config: the same controller code on
// the same y_k and r_k (round-trip numbers in both CSVs), ṙ and r̈ from the
// same reference at the same t. The only difference is cos/sin of ψ_meas
// (the simulator's from its plant step, ≤ 1e-14 relative), so τ and f̂
// agree to 1e-12 of each channel's largest magnitude (runtime_test's bound).
TEST_F(CliExport, ReplayOfASimulateLogReproducesItsTau) {
  ASSERT_EQ(
      Run({"simulate", "--config", kPaperJson, "--set", "sim.T=30", "--out", "run.csv", "--quiet"})
          .status,
      0);
  const testing::CliResult r = Run({"replay", "--config", kPaperJson, "--set", "sim.T=30", "--log",
                                    "run.csv", "--out", "tau.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable run = CsvTable::ReadFile(Work("run.csv").string());
  const CsvTable out = CsvTable::ReadFile(Work("tau.csv").string());
  ASSERT_EQ(out.rows(), run.rows());
  EXPECT_EQ(out.Numeric("t"), run.Numeric("t"));
  for (const char* col : {"tau_x", "tau_y", "tau_n", "fhat_x", "fhat_y", "fhat_n"}) {
    const std::vector<double> a = out.Numeric(col), b = run.Numeric(col);
    double scale = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      scale = std::max(scale, std::abs(b[k]));
      worst = std::max(worst, std::abs(a[k] - b[k]));
    }
    EXPECT_GT(scale, 0.0) << col;
    EXPECT_LE(worst, 1e-12 * scale) << col;
  }
}

// The firmware's path: the exported controller file, replayed on a log that
// carries the reference derivatives, commands exactly what the config's
// controller does on the same log (same parameters bit for bit, same
// inputs, same code), so the two outputs are byte-identical.
TEST_F(CliExport, ReplayOfTheExportedControllerFileMatchesTheConfig) {
  ASSERT_EQ(Run({"export", "--config", kPaperJson, "--format", "json", "--out", "ctl.json"}).status,
            0);
  std::string log =
      "t,x_meas,y_meas,psi_meas,xd,yd,psid,xd_dot,yd_dot,psid_dot,xd_ddot,yd_ddot,"
      "psid_ddot\n";
  for (int k = 0; k < 500; ++k) {
    const double t = k * 0.01;
    const double row[13] = {
        t, 0.5 * t + 0.01 * std::sin(t), 1.0, 0.2, 0.5 * t, 0.0, 0.1, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < 13; ++i) log += (i ? "," : "") + std::to_string(row[i]);
    log += "\n";
  }
  WriteWork("log.csv", log);
  ASSERT_EQ(
      Run({"replay", "--controller", "ctl.json", "--log", "log.csv", "--out", "a.csv"}).status, 0);
  ASSERT_EQ(Run({"replay", "--config", kPaperJson, "--log", "log.csv", "--out", "b.csv"}).status,
            0);
  const std::string a = testing::Slurp(Work("a.csv"));
  EXPECT_EQ(a, testing::Slurp(Work("b.csv")));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 501);
}

}  // namespace
}  // namespace usvtune
