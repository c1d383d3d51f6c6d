// The identification log reader (io/identification/identification_log_reader.h): which
// channels a log gives, column mapping, ψ unwrapping, and each bad-input
// class of the issue failing with the file, the line and the column; and
// the ident.json reader's ranges (io/identification/ident_config_reader.h).
#include "io/identification/identification_log_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "io/identification/ident_config_reader.h"
#include "io/json_path.h"

namespace usvtune {
namespace {

// Rows t = 0, 0.1, …; `cell(k, col)` gives the text of each cell.
template <typename Cell>
std::string Csv(const std::string& header, int rows, Cell cell) {
  std::string s = header + "\n";
  int cols = 1;
  for (char ch : header) cols += ch == ',';
  for (int k = 0; k < rows; ++k) {
    for (int c = 0; c < cols; ++c) {
      if (c) s += ',';
      s += cell(k, c);
    }
    s += "\n";
  }
  return s;
}

std::string Regular(int k, int c) {
  return c == 0 ? std::to_string(0.1 * k) : std::to_string(0.01 * (k + c));
}

// The message of the CsvError `text` raises.
std::string ErrorOf(const std::string& text, const LogReadOptions& o = {}) {
  try {
    ParseIdentificationLog(text, "log.csv", o);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "(no error)";
}

bool Has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(IdentificationLogReader, SimulateHeaderGivesAllSixChannelsAndIgnoresTheRest) {
  const std::string header =
      "t,x,y,psi,u,v,r,xd,yd,psid,tau_x,tau_y,tau_n,tauw_x,tauw_y,tauw_n,fhat_x,fhat_y,fhat_n,"
      "x_meas,y_meas,psi_meas";
  const IdentificationLog log = ParseIdentificationLog(Csv(header, 5, Regular), "sim.csv", {});
  EXPECT_EQ(log.size(), 5u);
  for (bool m : log.measured) EXPECT_TRUE(m);
  EXPECT_DOUBLE_EQ(log.z[2][3], std::stod(Regular(2, 4)));       // u is column 5
  EXPECT_DOUBLE_EQ(log.tau_b[3][1], std::stod(Regular(3, 11)));  // tau_y is column 12
}

TEST(IdentificationLogReader, MappedColumnsAndPartialChannels) {
  LogReadOptions o;
  o.columns[0] = "x_meas";
  o.required[0] = true;
  const IdentificationLog log =
      ParseIdentificationLog(Csv("t,x_meas,y,psi,tau_x,tau_y,tau_n,r", 4, Regular), "m.csv", o);
  EXPECT_TRUE(log.has_positions());
  EXPECT_FALSE(log.measured[3] || log.measured[4]);
  EXPECT_TRUE(log.measured[5]);
  EXPECT_DOUBLE_EQ(log.z[1][0], std::stod(Regular(1, 1)));
  // A column the config names must exist.
  const std::string e = ErrorOf(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 4, Regular), o);
  EXPECT_TRUE(Has(e, "log.csv:1: missing column \"x_meas\"")) << e;
}

TEST(IdentificationLogReader, HeadingIsUnwrapped) {
  // ψ logged wrapped into (−π, π]: a turn through π reads back continuous.
  const auto cell = [](int k, int c) {
    if (c == 0) return std::to_string(0.1 * k);
    if (c == 3) return std::to_string(std::remainder(3.0 + 0.1 * k, 2 * std::numbers::pi));
    return std::string("0");
  };
  const IdentificationLog log =
      ParseIdentificationLog(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 5, cell), "w.csv", {});
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(log.z[k][2], 3.0 + 0.1 * k, 1e-5) << k;
}

TEST(IdentificationLogReader, MissingColumnNamesTheColumnAndTheHeaderLine) {
  const std::string e = ErrorOf(Csv("t,x,y,psi,tau_x,tau_n", 4, Regular));
  EXPECT_TRUE(Has(e, "log.csv:1: missing column \"tau_y\"")) << e;
  const std::string g = ErrorOf(Csv("t,x,psi,u,v,tau_x,tau_y,tau_n", 4, Regular));
  EXPECT_TRUE(Has(g, "log.csv:1:") && Has(g, "\"y\"") && Has(g, "\"r\"")) << g;
}

TEST(IdentificationLogReader, BadCellsNameLineAndColumn) {
  for (const std::string bad : {"abc", "nan", "inf", "-Inf", ""}) {
    const auto cell = [&](int k, int c) { return k == 2 && c == 2 ? bad : Regular(k, c); };
    const std::string e = ErrorOf(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 5, cell));
    // Header on line 1, row k on line k + 2.
    EXPECT_TRUE(Has(e, "log.csv:4: column 3 \"y\"")) << bad << ": " << e;
  }
}

TEST(IdentificationLogReader, TimeNotStrictlyIncreasing) {
  const auto cell = [](int k, int c) {
    return c == 0 ? std::to_string(0.1 * (k == 3 ? 2 : k)) : std::string("0");
  };
  const std::string e = ErrorOf(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 6, cell));
  EXPECT_TRUE(Has(e, "log.csv:5: column 1 \"t\"") && Has(e, "strictly increasing")) << e;
}

TEST(IdentificationLogReader, IrregularSamplingBeyondTheTolerance) {
  // A dropped sample: t jumps from 0.4 to 0.6.
  const auto cell = [](int k, int c) {
    return c == 0 ? std::to_string(0.1 * (k < 5 ? k : k + 1)) : std::string("0");
  };
  const std::string e = ErrorOf(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 10, cell));
  EXPECT_TRUE(Has(e, "log.csv:7: column 1 \"t\"") && Has(e, "irregular sampling")) << e;
  // Jitter within the tolerance passes.
  LogReadOptions loose;
  loose.sampling_tolerance = 1.5;
  EXPECT_EQ(ErrorOf(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 10, cell), loose), "(no error)");
}

TEST(IdentificationLogReader, TooFewSamplesForTheSegment) {
  LogReadOptions o;
  o.minimum_samples = [](double Ts) { return static_cast<std::size_t>(std::lround(5.0 / Ts)) + 1; };
  o.needs = "one 5 s segment";
  const std::string e = ErrorOf(Csv("t,x,y,psi,tau_x,tau_y,tau_n", 20, Regular), o);
  EXPECT_TRUE(Has(e, "log.csv:21: column 1 \"t\"") && Has(e, "at least 51")) << e;
}

// ---- ident.json: the ranges are HullIdentifierOptions::IsValid's ---------------

// An out-of-range value in ident.json fails with IsValid's message for the
// same options, the C++ field replaced by the config's key: one rule, two
// spellings of its name.
TEST(IdentConfigReader, RangeErrorsAreIsValidsUnderTheConfigKey) {
  using Options = HullIdentifierOptions;
  struct Case {
    std::string set, key;
    std::function<void(Options&)> apply;
  };
  const std::vector<Case> cases = {
      {"segment_length=0", "segment_length", [](Options& o) { o.segment_length_s = 0; }},
      {"holdout=-0.1", "holdout", [](Options& o) { o.holdout_fraction = -0.1; }},
      {"holdout=0.95", "holdout", [](Options& o) { o.holdout_fraction = 0.95; }},
      {"channels=[]", "channels", [](Options& o) { o.use.fill(false); }},
      {"noise_std.psi=-2", "noise_std.psi", [](Options& o) { o.noise_std[2] = -2; }},
      {"fixed.m33=-1", "fixed.m33", [](Options& o) { o.fixed[2] = -1; }},
      // A damping coefficient may be 0 (a hull without that term), not < 0;
      // a mass must be > 0.
      {"initial.Nrr=-1", "initial.Nrr", [](Options& o) { o.initial[8] = -1; }},
      {"initial.m11=0", "initial.m11", [](Options& o) { o.initial[0] = 0; }},
      {"lower.Xu=-1", "lower.Xu", [](Options& o) { o.lower[3] = -1; }},
      {"upper.Yv=0", "upper.Yv", [](Options& o) { o.upper[4] = 0; }},
      {"continuity_std_ratio=0", "continuity_std_ratio",
       [](Options& o) { o.continuity_std_ratio = 0; }},
      {"loss.scale=-3", "loss.scale", [](Options& o) { o.loss_scale = -3; }},
      {"solver.function_tolerance=0", "solver.function_tolerance",
       [](Options& o) { o.function_tolerance = 0; }},
      {"solver.parameter_tolerance=-1", "solver.parameter_tolerance",
       [](Options& o) { o.parameter_tolerance = -1; }},
      {"solver.gradient_tolerance=0", "solver.gradient_tolerance",
       [](Options& o) { o.gradient_tolerance = 0; }},
      {"smoothing.window=0", "smoothing.window", [](Options& o) { o.smoothing.window_s = 0; }},
      {"warnings.relative_std=0", "warnings.relative_std",
       [](Options& o) { o.warn_relative_std = 0; }},
      {"warnings.correlation=1.5", "warnings.correlation",
       [](Options& o) { o.warn_correlation = 1.5; }},
  };
  for (const Case& c : cases) {
    Options o;
    c.apply(o);
    std::string why;
    ASSERT_FALSE(o.IsValid(&why)) << c.set;
    const std::string rule = why.substr(why.find(':'));
    std::string got;
    try {
      LoadIdentConfigText("{}", "i.json", std::vector<std::string>{c.set});
    } catch (const ConfigError& e) {
      got = e.what();
    }
    EXPECT_EQ(got, "i.json: " + c.key + rule) << c.set;
  }
  // The bounds themselves are accepted.
  for (const std::string set : {"holdout=0", "holdout=0.9", "warnings.correlation=1"})
    EXPECT_NO_THROW(LoadIdentConfigText("{}", "i.json", std::vector<std::string>{set})) << set;
}

// smoothing.window: "auto" (the default: no window_s, each derivative's
// window chosen from its noise) or a number of seconds; any other string
// names the one choice.
TEST(IdentConfigReader, SmoothingWindowIsAutoOrSeconds) {
  const IdentConfig def = LoadIdentConfigText("{}", "i.json", {});
  EXPECT_FALSE(def.identifier.smoothing.window_s.has_value());
  EXPECT_EQ(def.resolved["smoothing"]["window"], "auto");
  const IdentConfig fixed = LoadIdentConfigText(R"({"smoothing": {"window": 2.5}})", "i.json", {});
  ASSERT_TRUE(fixed.identifier.smoothing.window_s.has_value());
  EXPECT_EQ(*fixed.identifier.smoothing.window_s, 2.5);
  EXPECT_EQ(fixed.resolved["smoothing"]["window"], 2.5);
  const IdentConfig automatic =
      LoadIdentConfigText(R"({"smoothing": {"window": "auto"}})", "i.json", {});
  EXPECT_FALSE(automatic.identifier.smoothing.window_s.has_value());
  std::string got;
  try {
    LoadIdentConfigText(R"({"smoothing": {"window": "automatic"}})", "i.json", {});
  } catch (const ConfigError& e) {
    got = e.what();
  }
  EXPECT_NE(got.find("smoothing.window"), std::string::npos) << got;
  EXPECT_NE(got.find("\"auto\""), std::string::npos) << got;
}

}  // namespace
}  // namespace usvtune
