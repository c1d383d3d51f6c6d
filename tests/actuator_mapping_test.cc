// Thruster-level identification logs (issue 16 point 4, equations.md §13.8):
// logged actuator columns mapped to τ by a twin-thruster layout, a general
// allocation matrix, and a static thrust curve from shaft speeds. The logs
// come from testing/foreign_log_maker.h (an integration independent of
// core/sim), their τ split into thruster forces / speeds here and written
// as CSV text, so that the whole read path is exercised. Asserted: each
// mapping gives back the logged τ to rounding; an identity matrix on the τ
// columns is the τ fit to the last bit; the twin-thruster fit of a noisy
// log lands within 3 std of the hull; τ_y = 0 names the sway coefficients
// with their std; every bad field is an error naming its JSON path.
#include "optimizers/identification/actuator_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/config_reader.h"
#include "io/identification/ident_config_reader.h"
#include "io/identification/identification_log_reader.h"
#include "optimizers/identification/solver/hull_identifier.h"
#include "testing/foreign_log_maker.h"

namespace usvtune {
namespace {

using testing::ForeignTruth;
using testing::MakeForeignLog;

constexpr double kLever = 0.5;  // b [m]
constexpr double kK1 = 2e-5;    // thrust curve [N / rpm²]

std::string G17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// The log as CSV text: t, the six channels, τ, the twin-thruster forces
// F_l = τ_x/2 + τ_n/b, F_r = τ_x/2 − τ_n/b (the inverse of §13.8's layout)
// and the speeds n = sign(F) √(|F| / k1) of the thrust curve F = k1 n|n|.
std::string ThrusterCsv(const IdentificationLog& log) {
  std::string s = "t,x,y,psi,u,v,r,tau_x,tau_y,tau_n,F_l,F_r,n_l,n_r\n";
  for (std::size_t k = 0; k < log.size(); ++k) {
    const Eigen::Vector3d& tau = log.tau_b[k];
    const double fl = tau[0] / 2 + tau[2] / kLever, fr = tau[0] / 2 - tau[2] / kLever;
    s += G17(log.t[k]);
    for (int c = 0; c < 6; ++c) s += "," + G17(log.z[k][c]);
    for (double v :
         {tau[0], tau[1], tau[2], fl, fr, std::copysign(std::sqrt(std::abs(fl) / kK1), fl),
          std::copysign(std::sqrt(std::abs(fr) / kK1), fr)})
      s += "," + G17(v);
    s += "\n";
  }
  return s;
}

IdentificationLog Read(const std::string& csv, const std::string& config) {
  const IdentConfig c = LoadIdentConfigText(config, "i.json");
  return ParseIdentificationLog(csv, "exp.csv", c.log);
}

constexpr const char* kTwin =
    R"({"actuators": {"layout": "twin", "columns": ["F_l", "F_r"], "lever_arm": 0.5}})";
constexpr const char* kRpm =
    R"({"actuators": {"layout": "matrix", "columns": ["n_l", "n_r"],
        "matrix": [[1, 1], [0, 0], [0.25, -0.25]], "thrust_curve": {"k1": 2e-5}}})";
constexpr const char* kIdentity =
    R"({"actuators": {"layout": "matrix", "columns": ["tau_x", "tau_y", "tau_n"],
        "matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}})";

TEST(ActuatorMapping, EachLayoutGivesBackTheLoggedTau) {
  const IdentificationLog truth = MakeForeignLog(ForeignTruth(), 10.0, 60.0, 1.0, 5);
  const std::string csv = ThrusterCsv(truth);
  const IdentificationLog tau = Read(csv, "{}");
  // F_l + F_r and (b/2)(F_l − F_r) of %.17g-printed forces: a few ulp of
  // |τ| ≤ 2 (1e-15 absolute). The speeds go through √ and a square: the
  // relative error of n² is 2 ulp of n plus the print's, ~1e-15 of F;
  // 1e-13 leaves a margin of 100 for both.
  for (const char* config : {kTwin, kRpm}) {
    const IdentificationLog mapped = Read(csv, config);
    ASSERT_EQ(mapped.size(), tau.size());
    for (std::size_t k = 0; k < tau.size(); ++k)
      for (int j = 0; j < 3; ++j)
        ASSERT_NEAR(mapped.tau_b[k][j], tau.tau_b[k][j], 1e-13) << config << " k " << k;
  }
  // 1·τ_x + 0·τ_y + 0·τ_n is exact in floating point: the same bits.
  const IdentificationLog identity = Read(csv, kIdentity);
  for (std::size_t k = 0; k < tau.size(); ++k) ASSERT_EQ(identity.tau_b[k], tau.tau_b[k]) << k;
}

TEST(ActuatorMapping, IdentityAllocationFitIsTheTauFit) {
  const IdentificationLog truth = MakeForeignLog(ForeignTruth(), 10.0, 120.0, 1.0, 11);
  const std::string csv = ThrusterCsv(truth);
  HullIdentifierOptions o;
  o.threads = 1;
  const HullIdentificationResult a = IdentifyHull({Read(csv, "{}")}, o);
  const HullIdentificationResult b = IdentifyHull({Read(csv, kIdentity)}, o);
  ASSERT_EQ(a.failure, HullFitFailure::kNone) << a.failure_message;
  for (int i = 0; i < HullParams::kSize; ++i) {
    EXPECT_EQ(a.theta[i], b.theta[i]) << HullParams::kNames[i];
    EXPECT_EQ(a.std_dev[i], b.std_dev[i]) << HullParams::kNames[i];
  }
}

TEST(ActuatorMapping, NoisyTwinThrusterFitLandsWithinThreeStdAndNamesTheWeakSway) {
  // The issue's noise at 10 Hz, 300 s. With τ from the thruster columns
  // equal to the logged τ within 1e-15 (above), the fit is the τ fit, whose
  // std are calibrated (identification_foreign_log_test): each excited
  // coefficient within 3 std fails with probability 0.27 %.
  const HullParams truth = ForeignTruth();
  const IdentificationLog log =
      Read(ThrusterCsv(MakeForeignLog(truth, 10.0, 300.0, 1.0, 7)), kTwin);
  HullIdentifierOptions o;
  o.threads = 1;
  const HullIdentificationResult r = IdentifyHull({log}, o);
  ASSERT_EQ(r.failure, HullFitFailure::kNone) << r.failure_message;
  ASSERT_TRUE(r.summary.covariance_ok);
  for (int i = 0; i < HullParams::kSize; ++i) {
    if (r.at_bound[i]) continue;
    EXPECT_LE(std::abs(r.theta[i] - truth[i]), 3 * r.std_dev[i])
        << HullParams::kNames[i] << " = " << r.theta[i] << " ± " << r.std_dev[i];
  }
  // τ_y ≡ 0: the sway coefficients are named, each with its std.
  std::string sway;
  for (const std::string& w : r.warnings)
    if (w.rfind("tau_y is 0 in every log", 0) == 0) sway = w;
  ASSERT_FALSE(sway.empty());
  EXPECT_NE(sway.find("m22 = "), std::string::npos) << sway;
  EXPECT_NE(sway.find("Yv = "), std::string::npos) << sway;
  EXPECT_NE(sway.find("+-"), std::string::npos) << sway;
  for (const std::string& w : r.warnings) EXPECT_EQ(w.rfind("tau_x is 0", 0), std::string::npos);
}

TEST(ActuatorMapping, BadFieldsNameTheirPath) {
  struct Case {
    const char* config;
    const char* message;
  };
  const Case cases[] = {
      {R"({"actuators": {"columns": ["a", "b"], "lever_arm": 1}})",
       "i.json: actuators: missing required key \"layout\""},
      {R"({"actuators": {"layout": "quad", "columns": ["a", "b"]}})", "actuators.layout"},
      {R"({"actuators": {"layout": "twin", "columns": ["a", "b", "c"], "lever_arm": 1}})",
       "i.json: actuators.columns: has 3 names; the twin layout needs 2 (left, right)"},
      {R"({"actuators": {"layout": "twin", "columns": ["a", "b"], "lever_arm": 0}})",
       "actuators.lever_arm"},
      {R"({"actuators": {"layout": "twin", "columns": ["a", "b"]}})",
       "i.json: actuators: missing required key \"lever_arm\""},
      {R"({"actuators": {"layout": "twin", "columns": ["a", "a"], "lever_arm": 1}})",
       "i.json: actuators.columns[1]: \"a\" is listed twice"},
      {R"({"actuators": {"layout": "matrix", "columns": ["a"], "matrix": [[1], [0]]}})",
       "i.json: actuators.matrix: has 2 rows; 3 are needed (tau_x, tau_y, tau_n)"},
      {R"({"actuators": {"layout": "matrix", "columns": ["a", "b"], "matrix": [[1], [0], [0]]}})",
       "actuators.matrix[0]: has 1 element; expected 2"},
      {R"({"actuators": {"layout": "matrix", "columns": ["a"], "matrix": [[0], [0], [0]]}})",
       "i.json: actuators.matrix: all entries are 0 (no input)"},
      {R"({"actuators": {"layout": "matrix", "columns": ["a"], "matrix": [[1], [0], [0]],
           "lever_arm": 2}})",
       "actuators.lever_arm: is for layout \"twin\", not \"matrix\""},
      {R"({"actuators": {"layout": "twin", "columns": ["a", "b"], "lever_arm": 1,
           "thrust_curve": {"k3": 1}}})",
       "actuators.thrust_curve"},
      {R"({"actuators": {"layout": "twin", "columns": ["a", "b"], "lever_arm": 1,
           "thrust_curve": {}}})",
       "i.json: actuators.thrust_curve: k1 and k2 are both 0 (no thrust)"},
  };
  for (const Case& c : cases) {
    std::string got;
    try {
      LoadIdentConfigText(c.config, "i.json");
    } catch (const ConfigError& e) {
      got = e.what();
    }
    EXPECT_NE(got.find(c.message), std::string::npos) << c.config << "\ngot: " << got;
  }
  // A mapped column missing from the log names it.
  std::string got;
  try {
    Read("t,x,y,psi,F_l\n0,0,0,0,1\n0.1,0,0,0,1\n0.2,0,0,0,1\n", kTwin);
  } catch (const CsvError& e) {
    got = e.what();
  }
  EXPECT_NE(got.find("F_r"), std::string::npos) << got;
}

}  // namespace
}  // namespace usvtune
