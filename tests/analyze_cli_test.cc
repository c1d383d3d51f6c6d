// `usvtune analyze` through the real binary: the table's numbers are
// AnalyzeChannelLoop's (analysis/loop_analysis.h, equations.md §16) for the
// config's controller and for each variant of a gains file, built here from
// the config independently of the command; bad input exits 2 and writes
// nothing; --out writes analysis.json, frequency_response.csv and figures/.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/loop_analysis.h"
#include "core/control/linear_analysis.h"
#include "io/config_reader.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Result = testing::CliResult;
using testing::Slurp;

const std::string kTunePaper = std::string(USVTUNE_SOURCE_DIR) + "/configs/tune_paper.json";
constexpr const char* kChannels[] = {"x", "y", "psi"};
// The table prints "%.6g": 6 significant digits, so a relative 5e-6 of
// rounding; 1e-5 leaves room for it and nothing else.
constexpr double kTableRelTol = 1e-5;

// The expected row of channel i: GM, GMlo, PM, DM [s], DM [samples], Ms,
// Mt, ‖T_nu‖∞ m̂, ‖T_nu‖₂ m̂, ρ.
std::vector<double> ExpectedRow(const Scenario& s, int i) {
  const AdrcOptions& o = s.controller.adrc;
  const double Ts = s.sim.Ts, kappa = s.nominal[i] / s.plant[i];
  const ObserverSpec spec = o.ChannelSpec(i);
  const DiscreteEso<double> eso = DesignDiscreteEso<double>(spec, o.omega0[i], Ts, o.form);
  // The feedforward acts on the reference only: the loop at r = 0 does not see it.
  const ChannelLaw law = ChannelLaw::FromBandwidth(o.omegac[i], o.b0, false);
  const LoopMargins m = AnalyzeChannelLoop(eso, spec, law, kappa, Ts);
  const double rho = SpectralRadius(ChannelClosedLoop(eso, spec, law, kappa, Ts));
  return {m.gain_margin_db,
          m.gain_reduction_margin_db,
          m.phase_margin_deg,
          m.delay_margin_s,
          m.delay_margin_s / Ts,
          m.ms,
          m.mt,
          m.noise_hinf * s.nominal[i],
          m.noise_h2 * s.nominal[i],
          rho};
}

// "VARIANT ch" → its ten numbers, from the table on stdout.
std::map<std::string, std::vector<double>> ParseTable(const std::string& out) {
  std::map<std::string, std::vector<double>> rows;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream cells(line);
    std::string variant, ch;
    cells >> variant >> ch;
    if (ch != "x" && ch != "y" && ch != "psi") continue;
    std::vector<double> v;
    for (std::string c; cells >> c;) v.push_back(std::stod(c));
    rows[variant + " " + ch] = v;
  }
  return rows;
}

void ExpectRowsEqual(const std::vector<double>& got, const std::vector<double>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(got[k], want[k], kTableRelTol * std::abs(want[k])) << what << " column " << k;
}

// Two variants' gains in the layout `tune --out` writes.
const char* kGains = R"({"variants": [
  {"observer": "LESO", "gains": {"omega0": [14, 12, 9], "omegac": [3, 2.5, 2]}},
  {"observer": "HESO", "gains": {"omega0": [35, 35, 35], "omegac": [1.5, 1.5, 1.5],
                                 "omegad": [0.5, 1, 2]}}]})";

Scenario WithGains(Scenario s, ObserverKind kind, const std::vector<std::vector<double>>& g) {
  AdrcOptions& o = s.controller.adrc;
  o.observer = kind;
  for (int i = 0; i < 3; ++i) {
    o.omega0[i] = g[0][i];
    o.omegac[i] = g[1][i];
    if (g.size() > 2) o.omegad[i] = {g[2][i]};
  }
  return s;
}

class CliAnalyze : public testing::CliTest {};

TEST_F(CliAnalyze, TableIsAnalyzeChannelLoopOfTheConfig) {
  const Result r = Run({"analyze", "--config", kTunePaper});
  ASSERT_EQ(r.status, 0) << r.err;
  const Scenario s = LoadConfigFile(kTunePaper).scenario;
  const auto rows = ParseTable(r.out);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  for (int i = 0; i < 3; ++i)
    ExpectRowsEqual(rows.at(std::string("HESO ") + kChannels[i]), ExpectedRow(s, i), kChannels[i]);
}

TEST_F(CliAnalyze, TableIsAnalyzeChannelLoopOfEachGainsVariant) {
  WriteWork("g.json", kGains);
  const Scenario base = LoadConfigFile(kTunePaper).scenario;
  const Scenario leso = WithGains(base, ObserverKind::kLeso, {{14, 12, 9}, {3, 2.5, 2}});
  const Scenario heso =
      WithGains(base, ObserverKind::kHeso, {{35, 35, 35}, {1.5, 1.5, 1.5}, {0.5, 1, 2}});
  const Result r = Run({"analyze", "--config", kTunePaper, "--gains", "g.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = ParseTable(r.out);
  ASSERT_EQ(rows.size(), 6u) << r.out;
  for (int i = 0; i < 3; ++i) {
    ExpectRowsEqual(rows.at(std::string("LESO ") + kChannels[i]), ExpectedRow(leso, i),
                    std::string("LESO ") + kChannels[i]);
    ExpectRowsEqual(rows.at(std::string("HESO ") + kChannels[i]), ExpectedRow(heso, i),
                    std::string("HESO ") + kChannels[i]);
  }
  // --variant keeps one.
  const Result one =
      Run({"analyze", "--config", kTunePaper, "--gains", "g.json", "--variant", "HESO"});
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(ParseTable(one.out).size(), 3u) << one.out;
  EXPECT_EQ(ParseTable(one.out).count("LESO x"), 0u);
}

// The PID baseline (equations.md §16.5): its rows are AnalyzePidChannelLoop
// of the gains, for a pid config and for a gains file's PID entry.
std::vector<double> ExpectedPidRow(const Scenario& s, const PidGains& g, int i) {
  const double Ts = s.sim.Ts, kappa = s.nominal[i] / s.plant[i];
  const LoopMargins m = AnalyzePidChannelLoop(g, kappa, Ts);
  const double rho = SpectralRadius(ChannelPidClosedLoop(g, kappa, Ts));
  return {m.gain_margin_db,
          m.gain_reduction_margin_db,
          m.phase_margin_deg,
          m.delay_margin_s,
          m.delay_margin_s / Ts,
          m.ms,
          m.mt,
          m.noise_hinf * s.nominal[i],
          m.noise_h2 * s.nominal[i],
          rho};
}

TEST_F(CliAnalyze, TableIsTheLoopOfThePid) {
  const std::string pid_paper = std::string(USVTUNE_SOURCE_DIR) + "/configs/pid_paper.json";
  const Result r = Run({"analyze", "--config", pid_paper});
  ASSERT_EQ(r.status, 0) << r.err;
  const Scenario s = LoadConfigFile(pid_paper).scenario;
  auto rows = ParseTable(r.out);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  for (int i = 0; i < 3; ++i)
    ExpectRowsEqual(rows.at(std::string("PID ") + kChannels[i]),
                    ExpectedPidRow(s, PidGains::FromBandwidth(2, 100), i), kChannels[i]);

  WriteWork("pid.json", R"({"variants": [
    {"observer": "PID", "gains": {"omegac": [1.5, 2, 3], "omegaf": [40, 60, 80]}}]})");
  const Result g = Run({"analyze", "--config", kTunePaper, "--gains", "pid.json"});
  ASSERT_EQ(g.status, 0) << g.err;
  const Scenario base = LoadConfigFile(kTunePaper).scenario;
  rows = ParseTable(g.out);
  ASSERT_EQ(rows.size(), 3u) << g.out;
  const double wc[] = {1.5, 2, 3}, wf[] = {40, 60, 80};
  for (int i = 0; i < 3; ++i)
    ExpectRowsEqual(rows.at(std::string("PID ") + kChannels[i]),
                    ExpectedPidRow(base, PidGains::FromBandwidth(wc[i], wf[i]), i), kChannels[i]);
  // A file holding only the PID has no LESO to analyse.
  const Result bad =
      Run({"analyze", "--config", kTunePaper, "--gains", "pid.json", "--variant", "LESO"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("pid.json: variants: holds no LESO"), std::string::npos) << bad.err;
}

TEST_F(CliAnalyze, BadInputExits2AndWritesNothing) {
  WriteWork("g.json", kGains);
  WriteWork("bad.json", R"({"variants": [{"observer": "LESO", "gains": {"omega0": [1]}}]})");
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {{"--gains", "g.json", "--variant", "FOO"}, "FOO"},
      {{"--gains", "g.json", "--variant", "NHESO"}, "g.json: variants: holds no NHESO"},
      {{"--variant", "LESO"}, "--variant LESO: selects a variant of a --gains file"},
      {{"--gains", "missing.json"}, "missing.json: no such gains file"},
      {{"--gains", "bad.json"}, "bad.json: variants[0].gains"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"analyze", "--config", kTunePaper, "--out", "an"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = Run(args);
    EXPECT_EQ(r.status, 2) << c.expect << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << c.expect;
    EXPECT_EQ(WorkFiles(), (std::vector<std::string>{"bad.json", "g.json"})) << c.expect;
  }
  // An --out that holds an input.
  fs::create_directory(Work("d"));
  WriteWork("d/g.json", kGains);
  const Result r = Run({"analyze", "--config", kTunePaper, "--gains", "d/g.json", "--out", "d"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Slurp(Work("d/g.json")), kGains);
}

TEST_F(CliAnalyze, OutWritesTheDirectory) {
  WriteWork("g.json", kGains);
  const Result r = Run({"analyze", "--config", kTunePaper, "--gains", "g.json", "--out", "an"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json doc = json::parse(Slurp(Work("an/analysis.json")));
  ASSERT_EQ(doc["variants"].size(), 2u);
  const auto rows = ParseTable(r.out);
  for (const json& v : doc["variants"])
    for (const char* ch : kChannels) {
      const json& m = v["channels"][ch];
      const std::vector<double>& row = rows.at(v["observer"].get<std::string>() + " " + ch);
      EXPECT_NEAR(m["phase_margin_deg"].get<double>(), row[2], kTableRelTol * std::abs(row[2]));
      EXPECT_NEAR(m["spectral_radius"].get<double>(), row[9], kTableRelTol * row[9]);
      EXPECT_TRUE(m["closed_loop_stable"].get<bool>());
    }
  // 400 frequencies per variant and channel, |S| and |T| from the same L.
  std::istringstream csv(Slurp(Work("an/frequency_response.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "variant,channel,omega_rad_s,mag_L,phase_L_deg,mag_S,mag_T");
  int n = 0;
  while (std::getline(csv, line)) {
    ++n;
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 7u) << line;
    const double mag = std::stod(f[3]), ph = std::stod(f[4]) * M_PI / 180.0;
    const std::complex<double> L = std::polar(mag, ph);
    EXPECT_NEAR(std::stod(f[5]), std::abs(1.0 / (1.0 + L)), 1e-9 * std::stod(f[5]) + 1e-12);
    EXPECT_NEAR(std::stod(f[6]), std::abs(L / (1.0 + L)), 1e-9 * std::stod(f[6]) + 1e-12);
  }
  EXPECT_EQ(n, 2 * 3 * 400);
  if (r.err.find("plotting unavailable") == std::string::npos) {
    EXPECT_TRUE(fs::exists(Work("an/figures/bode_LESO.png"))) << r.err;
    EXPECT_TRUE(fs::exists(Work("an/figures/nyquist_HESO.png"))) << r.err;
  }
  // A second run replaces the directory as a whole; nothing is left beside it.
  const Result again = Run({"analyze", "--config", kTunePaper, "--gains", "g.json", "--variant",
                            "LESO", "--out", "an", "-q"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, "");
  EXPECT_EQ(json::parse(Slurp(Work("an/analysis.json")))["variants"].size(), 1u);
  EXPECT_FALSE(fs::exists(Work("an/figures/bode_HESO.png")));
  EXPECT_EQ(WorkFiles(), (std::vector<std::string>{"an", "g.json"}));
}

}  // namespace
}  // namespace usvtune
