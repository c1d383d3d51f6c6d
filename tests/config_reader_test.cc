// The JSON config reader (io/config_reader.h) and --set overrides
// (io/config_overrides.h): configs/paper.json is the paper's §5 scenario,
// it reproduces the shared conformance vector, and every class of bad
// input fails with a message naming the file and the JSON path.
#include "io/config_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/sim/simulator.h"
#include "io/closest_match.h"
#include "io/config_overrides.h"
#include "io/csv_table.h"
#include "io/json_reader.h"
#include "io/run_log_writer.h"
#include "testing/temp_dir.h"

#if __has_include("core/sim/paper_scenario.h")
#include "core/sim/paper_scenario.h"
#define USVTUNE_HAVE_PAPER_SCENARIO 1
#endif

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kPaperJson = std::string(USVTUNE_SOURCE_DIR) + "/configs/paper.json";

// ---- helpers ---------------------------------------------------------------

using testing::TempDir;

LoadedConfig Load(const std::string& text, const std::vector<std::string>& sets = {},
                  const fs::path& base = ".") {
  return LoadConfigText(text, "test.json", base, sets);
}

// The message of the ConfigError that loading `text` throws ("" if none).
std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {},
                    const fs::path& base = ".") {
  try {
    Load(text, sets, base);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << text << "\"\n does not contain\n\"" << part << "\"";
}

void ExpectVecEq(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << what << "[" << i << "]";
}

// Field-by-field equality (exact: the reader must not round anything).
void ExpectScenarioEq(const Scenario& a, const Scenario& b) {
  for (int i = 0; i < HullParams::kSize; ++i) {
    EXPECT_EQ(a.nominal[i], b.nominal[i]) << "nominal." << HullParams::kNames[i];
    EXPECT_EQ(a.plant[i], b.plant[i]) << "plant." << HullParams::kNames[i];
  }
  ASSERT_EQ(a.disturbances.size(), b.disturbances.size());
  for (std::size_t i = 0; i < a.disturbances.size(); ++i) {
    ASSERT_EQ(a.disturbances[i].index(), b.disturbances[i].index()) << "disturbance " << i;
    std::visit(
        [&](const auto& da) {
          using T = std::decay_t<decltype(da)>;
          const T& db = std::get<T>(b.disturbances[i]);
          if constexpr (std::is_same_v<T, BiasDisturbance>) {
            ExpectVecEq(da.value, db.value, "bias.value");
          } else if constexpr (std::is_same_v<T, SinusoidDisturbance>) {
            ExpectVecEq(da.amplitude, db.amplitude, "sinusoid.amplitude");
            ExpectVecEq(da.omega, db.omega, "sinusoid.omega");
            ExpectVecEq(da.phase, db.phase, "sinusoid.phase");
          } else if constexpr (std::is_same_v<T, PolynomialDisturbance>) {
            ExpectVecEq(da.d0, db.d0, "d0");
            ExpectVecEq(da.d1, db.d1, "d1");
            ExpectVecEq(da.d2, db.d2, "d2");
          } else if constexpr (std::is_same_v<T, WindOptions>) {
            EXPECT_EQ(da.speed_m_s, db.speed_m_s);
            EXPECT_EQ(da.direction_rad, db.direction_rad);
            EXPECT_EQ(da.rho_air, db.rho_air);
            EXPECT_EQ(da.cx, db.cx);
            EXPECT_EQ(da.cy, db.cy);
            EXPECT_EQ(da.cn, db.cn);
            EXPECT_EQ(da.length_m, db.length_m);
            EXPECT_EQ(da.frontal_area_m2, db.frontal_area_m2);
            EXPECT_EQ(da.lateral_area_m2, db.lateral_area_m2);
          } else {
            EXPECT_EQ(da.hs_m, db.hs_m);
            EXPECT_EQ(da.tp_s, db.tp_s);
            EXPECT_EQ(da.gamma, db.gamma);
            EXPECT_EQ(da.direction_rad, db.direction_rad);
            ExpectVecEq(da.gain, db.gain, "waves.gain");
            EXPECT_EQ(da.components, db.components);
            EXPECT_EQ(da.seed, db.seed);
          }
        },
        a.disturbances[i]);
  }
  ExpectVecEq(a.noise.std, b.noise.std, "noise.std");
  EXPECT_EQ(a.noise.seed, b.noise.seed);
  EXPECT_EQ(a.reference.type, b.reference.type);
  EXPECT_EQ(a.reference.x0, b.reference.x0);
  EXPECT_EQ(a.reference.y0, b.reference.y0);
  EXPECT_EQ(a.reference.psi0, b.reference.psi0);
  EXPECT_EQ(a.reference.radius, b.reference.radius);
  EXPECT_EQ(a.reference.speed, b.reference.speed);
  EXPECT_EQ(a.reference.clockwise, b.reference.clockwise);
  EXPECT_EQ(a.controller.type, b.controller.type);
  const AdrcOptions &ca = a.controller.adrc, &cb = b.controller.adrc;
  EXPECT_EQ(ca.observer, cb.observer);
  EXPECT_EQ(ca.geso_order, cb.geso_order);
  EXPECT_EQ(ca.form, cb.form);
  EXPECT_EQ(ca.omega0, cb.omega0);
  EXPECT_EQ(ca.omegac, cb.omegac);
  EXPECT_EQ(ca.omegad, cb.omegad);
  EXPECT_EQ(ca.b0, cb.b0);
  const ControllerOptions &xa = a.controller, &xb = b.controller;
  EXPECT_EQ(xa.mapping, xb.mapping);
  EXPECT_EQ(xa.feedforward, xb.feedforward);
  ASSERT_EQ(xa.tau_max.has_value(), xb.tau_max.has_value());
  if (xa.tau_max) ExpectVecEq(*xa.tau_max, *xb.tau_max, "tau_max");
  ASSERT_EQ(xa.tau_rate_max.has_value(), xb.tau_rate_max.has_value());
  if (xa.tau_rate_max) ExpectVecEq(*xa.tau_rate_max, *xb.tau_rate_max, "tau_rate_max");
  const OpenLoopOptions &oa = a.controller.open_loop, &ob = b.controller.open_loop;
  ASSERT_EQ(oa.schedule.has_value(), ob.schedule.has_value());
  if (oa.schedule) {
    EXPECT_EQ(oa.schedule->t, ob.schedule->t);
    ASSERT_EQ(oa.schedule->tau_b.size(), ob.schedule->tau_b.size());
    for (std::size_t i = 0; i < oa.schedule->tau_b.size(); ++i)
      ExpectVecEq(oa.schedule->tau_b[i], ob.schedule->tau_b[i], "schedule");
  }
  EXPECT_EQ(oa.excitation.type, ob.excitation.type);
  ExpectVecEq(oa.excitation.offset, ob.excitation.offset, "excitation.offset");
  ExpectVecEq(oa.excitation.amplitude, ob.excitation.amplitude, "excitation.amplitude");
  EXPECT_EQ(oa.excitation.omega_min, ob.excitation.omega_min);
  EXPECT_EQ(oa.excitation.omega_max, ob.excitation.omega_max);
  EXPECT_EQ(oa.excitation.components, ob.excitation.components);
  EXPECT_EQ(oa.excitation.seed, ob.excitation.seed);
  EXPECT_EQ(a.sim.T, b.sim.T);
  EXPECT_EQ(a.sim.Ts, b.sim.Ts);
  EXPECT_EQ(a.sim.substeps, b.sim.substeps);
  ExpectVecEq(a.sim.error_bound, b.sim.error_bound, "sim.error_bound");
  EXPECT_EQ(a.sim.velocity_bound, b.sim.velocity_bound);
  ExpectVecEq(a.sim.initial_state, b.sim.initial_state, "sim.initial_state");
}

// The paper's §5 scenario written out by hand (shared vectors README).
Scenario ExpectedPaperScenario() {
  Scenario s;
  s.nominal = PaperHull();
  s.plant = PaperHull();
  s.plant.m11 *= 1.2;
  s.plant.m22 *= 1.2;
  s.plant.m33 *= 1.2;
  SinusoidDisturbance sine;
  sine.amplitude = {3.0, 3.0, 1.0};
  sine.omega = {1.0, 1.0, 1.0};
  sine.phase = {0.0, -std::numbers::pi / 3.0, 0.0};
  s.disturbances = {sine, BiasDisturbance{{0.0, 0.0, 3.0}}};
  s.reference.type = ReferenceOptions::Type::kPaper;
  s.controller.type = ControllerOptions::Type::kAdrc;
  AdrcOptions& a = s.controller.adrc;
  a.observer = ObserverKind::kHeso;
  a.form = ObserverForm::kCurrent;
  a.omega0 = {10.0, 10.0, 10.0};
  a.omegac = {2.0, 2.0, 2.0};
  a.omegad = {{{1.0}, {1.0}, {1.0}}};
  s.controller.mapping = InputMapping::kRotated;
  s.controller.feedforward = true;
  s.controller.tau_max.reset();
  s.controller.tau_rate_max.reset();
  a.b0 = 1.0;
  s.sim.T = 100.0;
  s.sim.Ts = 0.01;
  s.sim.substeps = 1;
  return s;
}

// ---- configs/paper.json ------------------------------------------------------

TEST(PaperConfig, LoadsIntoThePaperScenario) {
  const LoadedConfig c = LoadConfigFile(kPaperJson);
  ExpectScenarioEq(c.scenario, ExpectedPaperScenario());
  EXPECT_FALSE(c.scenario.noise.enabled());
  EXPECT_EQ(c.steady_start, 50.0);  // default T/2
  EXPECT_EQ(c.scenario.sim.steps(), 10000);
}

#ifdef USVTUNE_HAVE_PAPER_SCENARIO
TEST(PaperConfig, EqualsCorePaperScenario) {
  ExpectScenarioEq(LoadConfigFile(kPaperJson).scenario, PaperScenario());
}
#endif

TEST(PaperConfig, WithShortHorizonReproducesConformanceVector) {
  const LoadedConfig c = LoadConfigFile(kPaperJson, std::vector<std::string>{"sim.T=20"});
  ASSERT_EQ(c.scenario.sim.T, 20.0);
  const Simulator sim(c.scenario);
  RunLogRecorder log(c.scenario.sim.steps());
  ASSERT_TRUE(sim.Run(log).stable);

  const CsvTable ref = CsvTable::ReadFile(std::string(USVTUNE_TEST_DATA_DIR) +
                                          "/vectors/paper_HESO_current_w0_10.csv");
  ASSERT_EQ(ref.rows(), 2001u);
  ASSERT_EQ(log.rows().size(), ref.rows());
  for (const std::string& name : ref.header()) {
    const auto col = std::find(kRunLogHeader.begin(), kRunLogHeader.end(), name);
    ASSERT_NE(col, kRunLogHeader.end()) << "the run log has no column " << name;
    const std::size_t c_log = col - kRunLogHeader.begin();
    const std::vector<double> expected = ref.Numeric(name);
    double scale = 0.0, worst = 0.0;
    std::size_t worst_row = 0;
    for (double x : expected) scale = std::max(scale, std::abs(x));
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const double d = std::abs(log.rows()[k][c_log] - expected[k]);
      if (d > worst) worst = d, worst_row = k;
    }
    EXPECT_LE(worst, 1e-9 * std::max(scale, 1e-300))
        << "column " << name << " row " << worst_row << " scale " << scale;
  }
}

TEST(PaperConfig, ResolvedConfigReadsBackToTheSameScenario) {
  const LoadedConfig c = LoadConfigFile(kPaperJson);
  const LoadedConfig again = ReadConfig(c.resolved, "resolved", ".");
  ExpectScenarioEq(again.scenario, c.scenario);
  EXPECT_EQ(again.steady_start, c.steady_start);
  EXPECT_EQ(again.resolved, c.resolved);
  EXPECT_EQ(c.resolved["controller"]["omega0"], json({10.0, 10.0, 10.0}));
  EXPECT_EQ(c.resolved["controller"]["tau_max"], json(nullptr));
  EXPECT_EQ(c.resolved["vessel"]["plant_scale"]["m22"], 1.2);
  EXPECT_EQ(c.resolved["vessel"]["plant_scale"]["Xu"], 1.0);
}

// ---- the PID baseline (equations.md §15) ------------------------------------

const std::string kPidPaperJson = std::string(USVTUNE_SOURCE_DIR) + "/configs/pid_paper.json";

TEST(PidConfig, ShippedExampleIsThePaperScenarioWithThePid) {
  const LoadedConfig c = LoadConfigFile(kPidPaperJson);
  const LoadedConfig paper = LoadConfigFile(kPaperJson);
  const ControllerOptions& p = c.scenario.controller;
  ASSERT_EQ(p.type, ControllerOptions::Type::kPid);
  for (int i = 0; i < 3; ++i) {
    const PidGains g = p.pid.ChannelGains(i);
    EXPECT_EQ(g.kp, 12.0);  // (15.4) at ωc = 2: 3ωc², ωc³, 3ωc
    EXPECT_EQ(g.ki, 8.0);
    EXPECT_EQ(g.kd, 6.0);
    EXPECT_EQ(g.omegaf, 100.0);
    EXPECT_DOUBLE_EQ(g.tt, std::sqrt(6.0 / 8.0));
  }
  // Everything but the controller is the paper's.
  json a = c.resolved, b = paper.resolved;
  a.erase("controller");
  b.erase("controller");
  EXPECT_EQ(a, b);
  EXPECT_EQ(c.resolved["controller"]["kp"], json(nullptr));
  EXPECT_EQ(c.resolved["controller"]["tt"], json(nullptr));
}

TEST(PidConfig, ResolvedConfigReadsBackToTheSameGains) {
  for (const std::string& text :
       {std::string(R"({"controller": {"type": "pid", "omegac": [1, 2, 3], "omegaf": 50}})"),
        std::string(R"({"controller": {"type": "pid", "kp": [1, 2, 3], "ki": 0.5, "kd": 2,
                        "tt": [1, 2, 3], "tau_max": 10, "feedforward": false}})")}) {
    const LoadedConfig c = Load(text);
    const LoadedConfig again = ReadConfig(c.resolved, "resolved", ".");
    EXPECT_EQ(again.resolved, c.resolved);
    for (int i = 0; i < 3; ++i) {
      const PidGains g = c.scenario.controller.pid.ChannelGains(i);
      const PidGains h = again.scenario.controller.pid.ChannelGains(i);
      EXPECT_EQ(g.kp, h.kp);
      EXPECT_EQ(g.ki, h.ki);
      EXPECT_EQ(g.kd, h.kd);
      EXPECT_EQ(g.omegaf, h.omegaf);
      EXPECT_EQ(g.tt, h.tt);
    }
    EXPECT_EQ(again.scenario.controller.tau_max, c.scenario.controller.tau_max);
    EXPECT_EQ(again.scenario.controller.feedforward, c.scenario.controller.feedforward);
  }
  const PidGains g = Load(R"({"controller": {"type": "pid", "kp": [1, 2, 3], "ki": 0.5,
                              "kd": 2}})")
                         .scenario.controller.pid.ChannelGains(1);
  EXPECT_EQ(g.kp, 2.0);
  EXPECT_DOUBLE_EQ(g.tt, 2.0);  // √(Kd/Ki) = √4
}

TEST(PidConfig, BadKeysNameTheFieldAndTheRule) {
  EXPECT_EQ(ErrorOf(R"({"controller": {"type": "pid", "kp": 3, "kd": 1}})"),
            "test.json: controller: a pid controller takes all three of \"kp\", \"ki\", "
            "\"kd\" or none; \"ki\" missing");
  EXPECT_EQ(ErrorOf(R"({"controller": {"type": "pid", "omegac": 2, "kp": 1, "ki": 1, "kd": 1}})"),
            "test.json: controller.omegac: not used with explicit kp, ki, kd (give one or the "
            "other)");
  EXPECT_EQ(ErrorOf(R"({"controller": {"type": "pid", "omegaf": -1}})"),
            "test.json: controller.omegaf: -1 must be > 0");
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"type": "pid", "tt": [1, 0, 1]}})"),
                       "controller.tt[1]: 0 must be > 0"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"type": "pid", "kp": 1, "ki": 1, "kd": 0}})"),
                       "controller.tt (x): the default sqrt(kd / ki) is 0 with kd = 0; give tt"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"type": "pid", "omega0": 10}})"),
                       "controller.omega0: not used by a controller of type \"pid\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"type": "pid", "omegaff": 10}})"),
                       R"(did you mean "omegaf"?)"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"omegaf": 10}})"),
                       "controller.omegaf: not used by a controller of type \"adrc\""));
}

// ---- defaults and accepted forms ---------------------------------------------

TEST(ConfigReader, EmptyObjectGivesTheDefaults) {
  const LoadedConfig c = Load("{}");
  ExpectScenarioEq(c.scenario, Scenario{});
  EXPECT_EQ(c.steady_start, 50.0);
}

TEST(ConfigReader, NullMeansTheDefault) {
  const LoadedConfig c =
      Load(R"({"sim": {"T": null}, "controller": {"tau_max": null}, "noise": null})");
  EXPECT_EQ(c.scenario.sim.T, 100.0);
  EXPECT_FALSE(c.scenario.controller.tau_max.has_value());
}

TEST(ConfigReader, VesselParamsAndPlantScale) {
  const LoadedConfig c = Load(R"({"vessel": {"preset": "cybership2", "params": {"Xu": 2.5},
                                             "plant_scale": {"m33": 2, "Nrr": 0.5}}})");
  const HullParams cs2 = Cybership2Hull();
  EXPECT_EQ(c.scenario.nominal.m11, cs2.m11);
  EXPECT_EQ(c.scenario.nominal.Xu, 2.5);
  EXPECT_EQ(c.scenario.plant.Xu, 2.5);  // params move the plant base too
  EXPECT_EQ(c.scenario.plant.m11, cs2.m11);
  EXPECT_EQ(c.scenario.plant.m33, 2 * cs2.m33);
  EXPECT_EQ(c.scenario.plant.Nrr, 0.5 * cs2.Nrr);
  EXPECT_EQ(c.scenario.nominal.m33, cs2.m33);
}

TEST(ConfigReader, DisturbanceTypes) {
  const LoadedConfig c = Load(R"({"disturbance": [
      {"type": "sinusoid", "amplitude": [1, 2, 3], "omega": [1, 2, 3], "phase": 0.5},
      {"type": "polynomial", "d1": [1, 0, 0]},
      {"type": "wind", "speed": 5, "direction": 1, "cx": 0.6},
      {"type": "waves", "hs": 0.1, "components": 20, "seed": 7}]})");
  ASSERT_EQ(c.scenario.disturbances.size(), 4u);
  const auto& s = std::get<SinusoidDisturbance>(c.scenario.disturbances[0]);
  ExpectVecEq(s.omega, Eigen::Vector3d(1, 2, 3), "omega");
  ExpectVecEq(s.phase, Eigen::Vector3d::Constant(0.5), "phase");
  const auto& p = std::get<PolynomialDisturbance>(c.scenario.disturbances[1]);
  ExpectVecEq(p.d0, Eigen::Vector3d::Zero(), "d0");
  ExpectVecEq(p.d1, Eigen::Vector3d(1, 0, 0), "d1");
  const auto& w = std::get<WindOptions>(c.scenario.disturbances[2]);
  EXPECT_EQ(w.speed_m_s, 5.0);
  EXPECT_EQ(w.cx, 0.6);
  EXPECT_EQ(w.cy, WindOptions{}.cy);
  const auto& v = std::get<WaveOptions>(c.scenario.disturbances[3]);
  EXPECT_EQ(v.hs_m, 0.1);
  EXPECT_EQ(v.components, 20);
  EXPECT_EQ(v.seed, 7u);
  EXPECT_EQ(v.tp_s, WaveOptions{}.tp_s);
}

TEST(ConfigReader, OmegadForms) {
  using Omegad = std::array<std::vector<double>, 3>;
  const auto read = [](const std::string& v) {
    return Load(R"({"controller": {"omegad": )" + v + "}}").scenario.controller.adrc.omegad;
  };
  EXPECT_EQ(read("2"), (Omegad{{{2}, {2}, {2}}}));
  EXPECT_EQ(read("[1, 2, 3]"), (Omegad{{{1}, {2}, {3}}}));
  EXPECT_EQ(read("[1, 2]"), (Omegad{{{1, 2}, {1, 2}, {1, 2}}}));
  EXPECT_EQ(read("[[1, 2], [3, 4], [5, 6]]"), (Omegad{{{1, 2}, {3, 4}, {5, 6}}}));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"omegad": [1, [2]]}})"), "controller.omegad[1]"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"omegad": [[1], [1, 2], [1]]}})"),
                       "controller.omegad[1]: has 2 frequencies; every channel needs the same"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"omegad": [[1], [1]]}})"),
                       "controller.omegad: has 2 frequency lists; expected 3"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"omegad": []}})"),
                       "controller.omegad: needs at least one frequency"));
  // 4 harmonics: 2 + 2·4 + 1 = 11 states > 10.
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"omegad": [1, 2, 3, 4]}})"),
                       "controller.omegad: 4 frequencies per channel give HESO 11 states"));
  // Ignored (but checked) for an observer without harmonics.
  EXPECT_EQ(ErrorOf(R"({"controller": {"observer": "LESO", "omegad": [1, 2, 3, 4]}})"), "");
}

TEST(ConfigReader, ControllerScalarsAndVectors) {
  const LoadedConfig c = Load(R"({"controller": {"observer": "NGESO", "geso_order": 4,
      "omega0": [5, 6, 7], "omegac": 3, "observer_form": "predictive", "mapping": "diagonal",
      "feedforward": false, "tau_max": 100, "tau_rate_max": [40, 40, 10], "b0": 2}})");
  const AdrcOptions& a = c.scenario.controller.adrc;
  const ControllerOptions& ctl = c.scenario.controller;
  EXPECT_EQ(a.observer, ObserverKind::kNgeso);
  EXPECT_EQ(a.geso_order, 4);
  EXPECT_EQ(a.omega0, (std::array<double, 3>{5, 6, 7}));
  EXPECT_EQ(a.omegac, (std::array<double, 3>{3, 3, 3}));
  EXPECT_EQ(a.form, ObserverForm::kPredictive);
  EXPECT_EQ(ctl.mapping, InputMapping::kDiagonal);
  EXPECT_FALSE(ctl.feedforward);
  ASSERT_TRUE(ctl.tau_max.has_value());
  ExpectVecEq(*ctl.tau_max, Eigen::Vector3d::Constant(100), "tau_max");
  ASSERT_TRUE(ctl.tau_rate_max.has_value());
  ExpectVecEq(*ctl.tau_rate_max, Eigen::Vector3d(40, 40, 10), "tau_rate_max");
  EXPECT_EQ(a.b0, 2.0);
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"observer": "GESO", "geso_order": 9}})"),
                       "controller.geso_order: geso_order 9 give GESO 11 states"));
}

TEST(ConfigReader, ReferenceAndSim) {
  const LoadedConfig c = Load(R"({"reference": {"type": "circle", "radius": 5, "speed": 1,
      "clockwise": true}, "sim": {"T": 10, "Ts": 0.02, "substeps": 4, "error_bound": [1, 2, 3],
      "velocity_bound": 9, "initial_state": [1, 2, 3, 4, 5, 6], "steady_start": 8}})");
  EXPECT_EQ(c.scenario.reference.type, ReferenceOptions::Type::kCircle);
  EXPECT_EQ(c.scenario.reference.radius, 5.0);
  EXPECT_TRUE(c.scenario.reference.clockwise);
  EXPECT_EQ(c.scenario.sim.substeps, 4);
  ExpectVecEq(c.scenario.sim.initial_state,
              (Eigen::Matrix<double, 6, 1>() << 1, 2, 3, 4, 5, 6).finished(), "initial_state");
  EXPECT_EQ(c.steady_start, 8.0);
  EXPECT_EQ(c.resolved["reference"],
            json::parse(R"({"type": "circle", "x0": 0.0, "y0": 0.0, "psi0": 0.0, "radius": 5.0,
                            "speed": 1.0, "clockwise": true})"));
  // A line at zero speed is a set point (station keeping).
  EXPECT_EQ(ErrorOf(R"({"reference": {"type": "line", "speed": 0}})"), "");
}

// ---- every class of error ------------------------------------------------------

TEST(ConfigErrors, UnknownKeySuggestsTheClosestValidKey) {
  EXPECT_EQ(ErrorOf(R"({"controler": {}})"),
            R"(test.json: unknown key "controler" at top level; did you mean "controller"?)");
  EXPECT_EQ(ErrorOf(R"({"controller": {"omgea0": 5}})"),
            R"(test.json: unknown key "omgea0" in controller; did you mean "omega0"?)");
  EXPECT_EQ(ErrorOf(R"({"disturbance": [{"type": "bias", "value": [0, 0, 0]},
                                        {"type": "waves", "seed": 1, "hs_m": 1}]})"),
            R"(test.json: unknown key "hs_m" in disturbance[1]; did you mean "hs"?)");
  // Nothing close: list the valid keys instead.
  EXPECT_TRUE(Contains(ErrorOf(R"({"sim": {"zzzzzzzz": 1}})"),
                       R"(unknown key "zzzzzzzz" in sim (valid keys: T, Ts, substeps,)"));
}

TEST(ConfigErrors, KeyOfAnotherVariantIsNamedAsSuch) {
  EXPECT_EQ(ErrorOf(R"({"controller": {"type": "open_loop", "omega0": 3, "excitation": {}}})"),
            "test.json: controller.omega0: not used by a controller of type \"open_loop\" "
            "(it takes: type, input_csv, excitation)");
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"excitation": {}}})"),
                       "controller.excitation: not used by a controller of type \"adrc\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"reference": {"type": "line", "radius": 3}})"),
                       "reference.radius: not used by a reference of type \"line\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"reference": {"radius": 3}})"),
                       "reference.radius: not used by a reference of type \"paper\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"disturbance": [{"type": "bias", "amplitude": [1, 1, 1]}]})"),
                       "disturbance[0].amplitude: not used by a disturbance of type \"bias\""));
}

TEST(ConfigErrors, WrongType) {
  EXPECT_EQ(ErrorOf(R"({"controller": {"omega0": "ten"}})"),
            R"(test.json: controller.omega0: "ten" must be a number > 0 or an array of 3 numbers)");
  EXPECT_EQ(ErrorOf(R"({"controller": {"feedforward": 1}})"),
            "test.json: controller.feedforward: 1 must be true or false");
  EXPECT_EQ(ErrorOf(R"({"sim": {"substeps": 2.5}})"),
            "test.json: sim.substeps: 2.5 must be an integer in [1, 10000]");
  EXPECT_EQ(ErrorOf(R"({"sim": {"error_bound": 3}})"),
            "test.json: sim.error_bound: 3 must be an array of 3 numbers");
  EXPECT_EQ(ErrorOf(R"({"sim": [1]})"), "test.json: sim: [1] must be an object");
  EXPECT_EQ(ErrorOf(R"({"disturbance": {"type": "bias"}})"),
            R"(test.json: disturbance: {"type":"bias"} must be an array of disturbance objects)");
  EXPECT_EQ(ErrorOf(R"({"noise": {"seed": -1}})"), "test.json: noise.seed: -1 must be >= 0");
  EXPECT_EQ(ErrorOf(R"({"controller": {"omega0": [1, "a", 3]}})"),
            R"(test.json: controller.omega0[1]: "a" must be a number > 0)");
  EXPECT_EQ(ErrorOf("[1, 2]"), "test.json: the configuration must be a JSON object, not [1,2]");
}

TEST(ConfigErrors, OutOfRange) {
  EXPECT_EQ(ErrorOf(R"({"controller": {"omega0": -3}})"),
            "test.json: controller.omega0: -3 must be > 0");
  EXPECT_EQ(ErrorOf(R"({"controller": {"omegac": [1, 0, 2]}})"),
            "test.json: controller.omegac[1]: 0 must be > 0");
  EXPECT_EQ(ErrorOf(R"({"noise": {"std": [0.1, -0.1, 0]}})"),
            "test.json: noise.std[1]: -0.1 must be >= 0");
  EXPECT_EQ(ErrorOf(R"({"vessel": {"plant_scale": 0}})"),
            "test.json: vessel.plant_scale: 0 must be > 0");
  EXPECT_EQ(ErrorOf(R"({"vessel": {"params": {"m11": -1}}})"),
            "test.json: vessel.params.m11: -1 must be > 0");
  EXPECT_EQ(ErrorOf(R"({"disturbance": [{"type": "wind", "speed": -1}]})"),
            "test.json: disturbance[0].speed: -1 must be >= 0");
  EXPECT_EQ(ErrorOf(R"({"sim": {"T": 10, "steady_start": 10}})"),
            "test.json: sim.steady_start: 10 must be < sim.T (10)");
  // The core's cross-field rule, reported with its path.
  EXPECT_TRUE(Contains(ErrorOf(R"({"sim": {"T": 1.005, "Ts": 0.01}})"), "test.json: sim.T: "));
  EXPECT_TRUE(Contains(ErrorOf(R"({"sim": {"T": 1.005, "Ts": 0.01}})"),
                       "must be a whole number of periods sim.Ts = 0.01"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"type": "open_loop",
                                 "excitation": {"omega_min": 2, "omega_max": 1}}})"),
                       "controller.excitation.omega_max: 1 must be > omega_min (2)"));
}

TEST(ConfigErrors, WrongArrayLength) {
  EXPECT_EQ(ErrorOf(R"({"sim": {"initial_state": [0, 0, 0]}})"),
            "test.json: sim.initial_state: has 3 elements; expected 6");
  EXPECT_EQ(ErrorOf(R"({"controller": {"omega0": [1, 2]}})"),
            "test.json: controller.omega0: has 2 elements; expected 3");
  EXPECT_EQ(ErrorOf(R"({"disturbance": [{"type": "bias", "value": [1]}]})"),
            "test.json: disturbance[0].value: has 1 element; expected 3");
}

TEST(ConfigErrors, BadEnumListsTheValidValues) {
  EXPECT_EQ(ErrorOf(R"({"controller": {"observer": "HES"}})"),
            "test.json: controller.observer: \"HES\" is not one of LESO, GESO, HESO, NLESO, "
            "NGESO, NHESO; did you mean \"HESO\"?");
  EXPECT_EQ(ErrorOf(R"({"controller": {"type": "lqr"}})"),
            "test.json: controller.type: \"lqr\" is not one of adrc, open_loop, pid");
  EXPECT_EQ(ErrorOf(R"({"disturbance": [{"type": "wave"}]})"),
            "test.json: disturbance[0].type: \"wave\" is not one of bias, sinusoid, polynomial, "
            "wind, waves; did you mean \"waves\"?");
  EXPECT_EQ(ErrorOf(R"({"vessel": {"preset": 3}})"),
            "test.json: vessel.preset: 3 must be one of paper, cybership2");
}

TEST(ConfigErrors, MissingRequiredKeys) {
  EXPECT_EQ(ErrorOf(R"({"disturbance": [{"value": [1, 1, 1]}]})"),
            "test.json: disturbance[0]: missing required key \"type\"");
  EXPECT_EQ(ErrorOf(R"({"disturbance": [{"type": "bias"}]})"),
            "test.json: disturbance[0]: missing required key \"value\"");
  EXPECT_TRUE(Contains(ErrorOf(R"({"controller": {"type": "open_loop"}})"),
                       "test.json: controller: an open_loop controller needs exactly one of "
                       "\"input_csv\" and \"excitation\"; neither is given"));
}

TEST(ConfigErrors, InvalidJsonNamesLineAndColumn) {
  const std::string msg = ErrorOf("{\n  \"sim\": {\"T\": 1,}\n}\n");
  EXPECT_TRUE(Contains(msg, "test.json:2:18: invalid JSON: ")) << msg;
  EXPECT_TRUE(Contains(ErrorOf("{\"sim\": {\"T\": 1, \"T\": 2}}"),
                       "test.json: sim.T: duplicate key \"T\""));
  EXPECT_TRUE(Contains(ErrorOf("{\"disturbance\": [{}, {\"type\": \"bias\", \"type\": \"bias\"}]}"),
                       "test.json: disturbance[1].type: duplicate key \"type\""));
  EXPECT_TRUE(Contains(ErrorOf(""), "test.json:1:1: invalid JSON: "));
}

TEST(ConfigErrors, MissingFile) {
  try {
    LoadConfigFile("/nonexistent/usvtune.json");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/usvtune.json: cannot open the config file: No such file or directory");
  }
}

// ---- open-loop input_csv ------------------------------------------------------------

std::string OpenLoopCsvConfig(const std::string& file) {
  return R"({"controller": {"type": "open_loop", "input_csv": ")" + file +
         R"("}, "sim": {"T": 1}})";
}

TEST(OpenLoopInput, ReadsScheduleRelativeToTheConfigDirectory) {
  TempDir dir;
  dir.Write("in.csv", "t, tau_x,tau_y,tau_n,label\n0,1,2,3,start\r\n\n0.5,4,5,6,end\n");
  const LoadedConfig c = Load(OpenLoopCsvConfig("in.csv"), {}, dir.path());
  const OpenLoopOptions& o = c.scenario.controller.open_loop;
  ASSERT_TRUE(o.schedule.has_value());
  EXPECT_EQ(o.schedule->t, (std::vector<double>{0.0, 0.5}));
  ExpectVecEq(o.schedule->tau_b[1], Eigen::Vector3d(4, 5, 6), "tau_b[1]");
  EXPECT_EQ(c.resolved["controller"]["input_csv"], (dir.path() / "in.csv").string());
  // It runs.
  EXPECT_TRUE(Simulator(c.scenario).Run([](const StepSample&) {}).stable);
}

TEST(OpenLoopInput, CsvProblemsNameFileLineAndColumn) {
  TempDir dir;
  const std::string csv = (dir.path() / "in.csv").string();
  const auto error = [&](const std::string& text) {
    dir.Write("in.csv", text);
    return ErrorOf(OpenLoopCsvConfig("in.csv"), {}, dir.path());
  };
  EXPECT_EQ(error("t,tau_x,tau_n\n0,1,2\n"),
            "test.json: controller.input_csv: " + csv +
                ":1: missing column \"tau_y\" (header: t,tau_x,tau_n)");
  EXPECT_EQ(error("t,tau_x,tau_y,tau_n\n0,1,2,3\n0.1,1,abc,3\n"),
            "test.json: controller.input_csv: " + csv +
                ":3: column 3 \"tau_y\": \"abc\" is not a number");
  EXPECT_EQ(error("t,tau_x,tau_y,tau_n\n0,1,2,3\n0.2,1,2,3\n0.1,1,2,3\n"),
            "test.json: controller.input_csv: " + csv +
                ":4: t = 0.1 is not greater than the previous t = 0.2 (t must be strictly "
                "increasing)");
  EXPECT_EQ(error("t,tau_x,tau_y,tau_n\n0,1,2\n"),
            "test.json: controller.input_csv: " + csv + ":2: has 3 cells; the header has 4");
  EXPECT_TRUE(Contains(error("t,tau_x,tau_y,tau_n\n0,1,inf,3\n"),
                       ":2: column 3 \"tau_y\": \"inf\" is not finite"));
  EXPECT_TRUE(Contains(error("t,tau_x,tau_y,tau_n\n"), "no data rows"));
  EXPECT_TRUE(Contains(ErrorOf(OpenLoopCsvConfig("missing.csv"), {}, dir.path()),
                       "missing.csv: cannot open file"));
}

// ---- csv reference ------------------------------------------------------------------

std::string CsvReferenceConfig(const std::string& file, double T = 20.0) {
  std::ostringstream s;
  s << R"({"reference": {"type": "csv", "file": ")" << file << R"("}, "sim": {"T": )" << T << "}}";
  return s.str();
}

// The paper reference, eq. (35), tabulated every h seconds over [0, T].
std::string PaperReferenceCsv(double h, double T) {
  std::ostringstream out;
  out.precision(17);
  out << "t,xd,yd,psid,extra\n";
  const Reference paper;
  for (int k = 0; k * h <= T + 1e-12; ++k) {
    const ReferenceSample r = paper.Evaluate(k * h);
    out << k * h << "," << r.r[0] << "," << r.r[1] << "," << r.r[2] << ",0\n";
  }
  return out.str();
}

TEST(CsvReference, ATabulatedPaperReferenceRunsLikeThePaperOne) {
  TempDir dir;
  dir.Write("ref.csv", PaperReferenceCsv(0.05, 20.0));
  const LoadedConfig c = Load(CsvReferenceConfig("ref.csv"), {}, dir.path());
  ASSERT_EQ(c.scenario.reference.type, ReferenceOptions::Type::kTable);
  EXPECT_EQ(c.resolved["reference"]["file"], (dir.path() / "ref.csv").string());
  // The spline's truncation error on y_d = 10 cos(0.01 t) is about
  // h^4 |y''''| / 384 ≈ 2e-15 m, and x_d, ψ_d (a line, a constant) are
  // reproduced exactly. What remains is rounding: the tabulated values
  // (|r| ≤ 10) carry u = 1.1e-16 relative, and the p-th derivative divides
  // it by h^p, amplified at the not-a-knot ends; 1000 u |r| / h^p bounds
  // it (measured: 2e-14, 2e-12, 1.7e-10 for p = 0, 1, 2).
  Scenario analytic = c.scenario;
  analytic.reference = ReferenceOptions{};
  std::vector<StepSample> a, b;
  Simulator(c.scenario).Run([&](const StepSample& s) { a.push_back(s); });
  Simulator(analytic).Run([&](const StepSample& s) { b.push_back(s); });
  ASSERT_EQ(a.size(), b.size());
  const double u = 1.1e-16, h = 0.05, bound = 1000 * u * 10;
  double e0 = 0.0, e1 = 0.0, e2 = 0.0, state = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    e0 = std::max(e0, (a[k].ref.r - b[k].ref.r).cwiseAbs().maxCoeff());
    e1 = std::max(e1, (a[k].ref.rd - b[k].ref.rd).cwiseAbs().maxCoeff());
    e2 = std::max(e2, (a[k].ref.rdd - b[k].ref.rdd).cwiseAbs().maxCoeff());
    state = std::max(state, (a[k].x - b[k].x).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(e0, bound);
  EXPECT_LT(e1, bound / h);
  EXPECT_LT(e2, bound / (h * h));
  // Through the loop the reference differences give state differences of
  // the same size (measured: 7e-12 m), far below any tracking error.
  EXPECT_LT(state, 1e-9);
}

TEST(CsvReference, AWrappedHeadingIsUnwrapped) {
  // ψ_d = 0.5 t written modulo 2π into [−π, π]: ψ̇_d must stay 0.5.
  TempDir dir;
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,xd,yd,psid\n";
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    csv << t << ",0,0," << std::remainder(0.5 * t, 2 * std::numbers::pi) << "\n";
  }
  dir.Write("ref.csv", csv.str());
  const LoadedConfig c = Load(CsvReferenceConfig("ref.csv"), {}, dir.path());
  const Reference r(c.scenario.reference);
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k;
    const ReferenceSample s = r.Evaluate(t);
    EXPECT_NEAR(s.r[2], 0.5 * t, 1e-12) << "t = " << t;
    EXPECT_NEAR(s.rd[2], 0.5, 1e-11) << "t = " << t;
  }
}

TEST(CsvReference, ProblemsNameTheFileTheLineAndTheColumn) {
  TempDir dir;
  const std::string csv = (dir.path() / "ref.csv").string();
  const auto error = [&](const std::string& text, double T = 0.3) {
    dir.Write("ref.csv", text);
    return ErrorOf(CsvReferenceConfig("ref.csv", T), {}, dir.path());
  };
  const std::string rows = "0,0,0,0\n0.1,1,0,0\n0.2,2,0,0\n0.3,3,0,0\n";
  EXPECT_EQ(error("t,xd,yd\n0,0,0\n"),
            "test.json: reference.file: " + csv + ":1: missing column \"psid\" (header: t,xd,yd)");
  EXPECT_EQ(error("t,xd,yd,psid\n0,0,0,0\n0.1,1,0,0\n0.1,2,0,0\n0.3,3,0,0\n"),
            "test.json: reference.file: " + csv +
                ":4: t = 0.1 is not greater than the previous t = 0.1 (t must be strictly "
                "increasing)");
  EXPECT_EQ(error("t,xd,yd,psid\n0,0,0,0\n0.1,1,0,0\n0.2,2,0,0\n"),
            "test.json: reference.file: " + csv +
                ": 3 data rows; a csv reference needs at least 4 (a cubic spline)");
  EXPECT_TRUE(Contains(error("t,xd,yd,psid\n0,0,0,0\n0.1,nan,0,0\n"), ":3: column 2 \"xd\""));
  EXPECT_EQ(error("t,xd,yd,psid\n" + rows, 0.5),
            "test.json: reference.file: the table covers t in [0, 0.3] s; the run needs [0, 0.5] "
            "(sim.T)");
  EXPECT_EQ(error("t,xd,yd,psid\n" + rows), "");
  EXPECT_TRUE(Contains(ErrorOf(R"({"reference": {"type": "csv"}})"),
                       "reference.file: a csv reference needs a \"file\""));
  EXPECT_TRUE(Contains(ErrorOf(R"({"reference": {"type": "csv", "file": "ref.csv", "radius": 2}})"),
                       "radius"));
  EXPECT_TRUE(Contains(ErrorOf(CsvReferenceConfig("missing.csv"), {}, dir.path()),
                       "missing.csv: cannot open file"));
}

// ---- --set ---------------------------------------------------------------------------

TEST(ConfigOverrides, ValueIsJsonOrElseAString) {
  EXPECT_EQ(ParseOverride("sim.T=200").value, json(200));
  EXPECT_EQ(ParseOverride("controller.observer=GESO").value, json("GESO"));
  EXPECT_EQ(ParseOverride("controller.observer=\"GESO\"").value, json("GESO"));
  EXPECT_EQ(ParseOverride("controller.omega0=[5,5,5]").value, json({5, 5, 5}));
  EXPECT_EQ(ParseOverride("controller.feedforward=false").value, json(false));
  EXPECT_EQ(ParseOverride("controller.tau_max=null").value, json(nullptr));
  EXPECT_EQ(ParseOverride("a.b=[1,2").value, json("[1,2"));
  EXPECT_EQ(ParseOverride("a=x=y").value, json("x=y"));  // split at the first '='
  EXPECT_EQ(ParseOverride("a=").value, json(""));
}

TEST(ConfigOverrides, PathsIndexArraysAndCreateObjects) {
  json doc = json::parse(R"({"disturbance": [{"type": "bias", "value": [0, 0, 0]}]})");
  ApplyOverride(ParseOverride("disturbance.0.value=[1,2,3]"), &doc);
  EXPECT_EQ(doc["disturbance"][0]["value"], json({1, 2, 3}));
  ApplyOverride(ParseOverride("disturbance[0].value[2]=9"), &doc);
  EXPECT_EQ(doc["disturbance"][0]["value"], json({1, 2, 9}));
  ApplyOverride(ParseOverride(R"(disturbance.1={"type":"bias","value":[0,0,1]})"), &doc);
  EXPECT_EQ(doc["disturbance"].size(), 2u);  // one past the end appends
  ApplyOverride(ParseOverride("noise.std=0.1"), &doc);
  EXPECT_EQ(doc["noise"]["std"], json(0.1));
  EXPECT_THROW(ApplyOverride(ParseOverride("disturbance.5.value=1"), &doc), ConfigError);
  try {
    ApplyOverride(ParseOverride("noise.std.x=1"), &doc);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--set noise.std.x=1: noise.std is number, not an object");
  }
}

TEST(ConfigOverrides, AppliedBeforeValidation) {
  const LoadedConfig c =
      LoadConfigFile(kPaperJson, std::vector<std::string>{"controller.observer=GESO", "sim.T=20",
                                                          "controller.omega0=[5,6,7]", "sim.T=30",
                                                          "disturbance.0.amplitude=[1,1,1]"});
  EXPECT_EQ(c.scenario.controller.adrc.observer, ObserverKind::kGeso);
  EXPECT_EQ(c.scenario.sim.T, 30.0);  // in order: the last wins
  EXPECT_EQ(c.scenario.controller.adrc.omega0, (std::array<double, 3>{5, 6, 7}));
  ExpectVecEq(std::get<SinusoidDisturbance>(c.scenario.disturbances[0]).amplitude,
              Eigen::Vector3d::Ones(), "amplitude");
  EXPECT_EQ(c.resolved["controller"]["observer"], "GESO");
}

TEST(ConfigOverrides, NewKeyIsCaughtAsUnknown) {
  try {
    LoadConfigFile(kPaperJson, std::vector<std::string>{"controller.omegaa=3"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              kPaperJson + ": unknown key \"omegaa\" in controller; did you mean \"omega0\"?");
  }
  EXPECT_TRUE(Contains(ErrorOf("{}", {"controller.observer=HSEO"}),
                       "controller.observer: \"HSEO\" is not one of"));
}

TEST(ConfigOverrides, MalformedAssignment) {
  EXPECT_EQ(ErrorOf("{}", {"sim.T"}), "--set sim.T: expected path=value (no '=')");
  EXPECT_EQ(ErrorOf("{}", {"=3"}), "--set =3: empty path before '='");
  EXPECT_TRUE(Contains(ErrorOf("{}", {"sim..T=3"}), "empty segment"));
  // Reported even when the file is broken too: the command line is checked first.
  EXPECT_EQ(ErrorOf("{", {"sim.T"}), "--set sim.T: expected path=value (no '=')");
}

// ---- small pieces ----------------------------------------------------------------------

TEST(Quoted, WrapsTheTextUnchangedInDoubleQuotes) {
  // Messages quote names as given; escaping is ConfigError's, for the line.
  for (const std::string s : {"", "LESO", "a \"b\" c", "x,y/z"}) {
    const std::string q = Quoted(s);
    ASSERT_EQ(q.size(), s.size() + 2) << q;
    EXPECT_EQ(q.front(), '"');
    EXPECT_EQ(q.back(), '"');
    EXPECT_EQ(q.substr(1, s.size()), s);
  }
}

TEST(ClosestMatch, EditDistanceCountsTranspositionsAsOne) {
  EXPECT_EQ(EditDistance("omgea0", "omega0"), 1);
  EXPECT_EQ(EditDistance("controler", "controller"), 1);
  EXPECT_EQ(EditDistance("T", "t"), 0);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  const std::array<std::string_view, 3> keys = {"alpha", "beta", "gamma"};
  EXPECT_EQ(ClosestMatch("gama", keys), "gamma");
  EXPECT_EQ(ClosestMatch("zzzzz", keys), std::nullopt);
  // The core's field names carry units; the config's keys do not.
  const std::array<std::string_view, 3> wind = {"speed", "direction", "frontal_area"};
  EXPECT_EQ(ClosestMatch("speed_m_s", wind), "speed");
  EXPECT_EQ(ClosestMatch("frontal_area_m2", wind), "frontal_area");
}

TEST(CsvTable, ReadsNumbersWithSignsAndExponents) {
  const CsvTable t = CsvTable::Parse("a,b\n+1.5,-2e-3\n 3 ,\t4\n", "mem.csv");
  EXPECT_EQ(t.Numeric("a"), (std::vector<double>{1.5, 3.0}));
  EXPECT_EQ(t.Numeric("b"), (std::vector<double>{-2e-3, 4.0}));
  EXPECT_EQ(t.line(1), 3);
  EXPECT_THROW(CsvTable::Parse("a,a\n1,2\n", "mem.csv"), CsvError);
}

}  // namespace
}  // namespace usvtune
