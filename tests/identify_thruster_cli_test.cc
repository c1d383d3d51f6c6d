// `usvtune identify` on the shipped thruster-level example (issue 16
// point 4): configs/logs/twin_thruster_10hz.csv, written by
// tools/make_twin_thruster_log.py's own Fossen integration (not usvtune
// simulate), identified end to end from thruster forces
// (configs/identify_twin_thruster.json) and from shaft speeds through a
// thrust curve (configs/identify_twin_thruster_rpm.json), and with the
// thrust gain k identified against a fixed mass
// (configs/identify_twin_thruster_gain.json); a bad actuator field, or a
// thrust gain with nothing to fix its scale, exits 2 and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/model/vessel_model.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;
using Result = testing::CliResult;

const std::string kConfigs = std::string(USVTUNE_SOURCE_DIR) + "/configs/";
const std::string kLog = kConfigs + "logs/twin_thruster_10hz.csv";

// The script's hull (testing/foreign_log_maker.h ForeignTruth): no
// quadratic damping.
constexpr double kTruth[HullParams::kSize] = {25.8, 33.8, 6.0, 2.0, 60.0, 6.0, 0.0, 0.0, 0.0};

class CliIdentifyThrusters : public testing::CliTest {};

TEST_F(CliIdentifyThrusters, ShippedTwinThrusterExampleEndToEnd) {
  for (const char* config : {"identify_twin_thruster.json", "identify_twin_thruster_rpm.json"}) {
    fs::remove(Work("hull.json"));
    const Result r =
        RunLine("identify --log " + kLog + " --config " + kConfigs + config + " --out hull.json");
    ASSERT_EQ(r.status, 0) << config << "\n" << r.out << r.err;
    const json hull = json::parse(Slurp(Work("hull.json")));
    // The issue's noise at 10 Hz over 300 s: an excited coefficient within
    // 4 of its std (a 6e-5 two-sided chance each with calibrated std); a
    // quadratic one at its bound 0, or 0 within 4 std of it.
    for (int i = 0; i < HullParams::kSize; ++i) {
      const std::string n(HullParams::kNames[i]);
      const double est = hull["params"][n].get<double>();
      const double sd = hull["std"][n].is_number() ? hull["std"][n].get<double>() : 0.0;
      EXPECT_LE(std::abs(est - kTruth[i]), 4 * sd + (i >= 6 ? 1e-9 : 0.0))
          << config << ": " << n << " = " << est << " ± " << sd;
    }
    bool named = false;
    for (const json& w : hull["warnings"])
      named |= w.get<std::string>().rfind("tau_y is 0 in every log", 0) == 0;
    EXPECT_TRUE(named) << config << ": " << hull["warnings"].dump();
  }
}

TEST_F(CliIdentifyThrusters, ShippedThrustGainExampleRecoversK) {
  // The script's curve is k1 = 2e-5; the config starts at 1.5e-5 with m11
  // fixed at the truth, so the surge equation fixes the scale. Within 4
  // reported std, as the coefficients above.
  const Result r = RunLine("identify --log " + kLog + " --config " + kConfigs +
                           "identify_twin_thruster_gain.json --out hull.json");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("thrust_curve.k1"), std::string::npos) << r.out;
  const json hull = json::parse(Slurp(Work("hull.json")));
  const json& k = hull["actuators"]["thrust_curve.k1"];
  ASSERT_TRUE(k["std"].is_number()) << hull["actuators"].dump();
  const double est = k["value"].get<double>(), sd = k["std"].get<double>();
  EXPECT_GT(sd, 0);
  EXPECT_LE(std::abs(est - 2e-5), 4 * sd) << est << " +- " << sd;
  EXPECT_EQ(k["initial"].get<double>(), 1.5e-5);
  EXPECT_LE(k["ci95"][0].get<double>(), est);
  EXPECT_GE(k["ci95"][1].get<double>(), est);
  EXPECT_EQ(hull["params"]["m11"].get<double>(), 25.8);
}

TEST_F(CliIdentifyThrusters, ThrustGainWithoutFixedScaleExitsTwo) {
  WriteWork("gain.json", R"({"actuators": {"layout": "twin", "columns": ["n_l", "n_r"],
      "lever_arm": 0.5, "thrust_curve": {"k1": {"identify": true, "initial": 1.5e-5}}}})");
  const Result r = RunLine("identify --log " + kLog + " --config gain.json --out hull.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("gain.json: actuators.thrust_curve.k1.identify"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("fix m11 or m33"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("hull.json")));
}

TEST_F(CliIdentifyThrusters, BadActuatorFieldExitsTwoAndWritesNothing) {
  WriteWork("bad.json",
            R"({"actuators": {"layout": "twin", "columns": ["F_l", "F_r"], "lever_arm": -1}})");
  Result r = RunLine("identify --log " + kLog + " --config bad.json --out hull.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.json: actuators.lever_arm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("hull.json")));
  WriteWork("bad.json",
            R"({"actuators": {"layout": "twin", "columns": ["F_l", "F_x"], "lever_arm": 1}})");
  r = RunLine("identify --log " + kLog + " --config bad.json --out hull.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("\"F_x\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Work("hull.json")));
}

}  // namespace
}  // namespace usvtune
