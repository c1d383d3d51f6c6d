// Hostile and careless input to the config, JSON and CSV readers: integers
// that do not fit, deep nesting, null array elements, malformed --set,
// overflowing cost weights, a BOM, a directory, control characters in
// keys, and which folder a relative file name is resolved against. Each
// is a clear error (or, for the BOM, accepted), never a silent default.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/bench/bench_config_reader.h"
#include "io/config_overrides.h"
#include "io/config_reader.h"
#include "io/csv_table.h"
#include "io/identification/ident_config_reader.h"
#include "io/identification/identification_log_reader.h"
#include "io/json_reader.h"
#include "io/tuning/tune_config_reader.h"
#include "testing/temp_dir.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;
using Sets = std::vector<std::string>;

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << text << "\"\n does not contain\n\"" << part << "\"";
}

template <typename F>
std::string ErrorFrom(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const CsvError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string ConfigErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  return ErrorFrom([&] { LoadConfigText(text, "test.json", ".", sets); });
}
std::string TuneErrorOf(const std::vector<std::string>& sets) {
  return ErrorFrom([&] { LoadTuneConfigText("{}", "tune.json", ".", sets); });
}
const std::string kBenchBase = R"({"base": {"sim": {"T": 2}}, "scenarios": [{"name": "a"}]})";
std::string BenchErrorOf(const std::vector<std::string>& sets) {
  return ErrorFrom([&] { LoadBenchConfigText(kBenchBase, "b.json", ".", sets, nullptr); });
}
std::string IdentErrorOf(const std::vector<std::string>& sets) {
  return ErrorFrom([&] { LoadIdentConfigText("{}", "i.json", sets); });
}

using testing::TempDir;

// Runs the test body in `dir`, back in the old working directory after.
class ScopedCwd {
 public:
  explicit ScopedCwd(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~ScopedCwd() { fs::current_path(old_); }

 private:
  fs::path old_;
};

// ---- integers are range-checked before they are narrowed ------------------

TEST(IntegerLimits, ValuesBeyondTheDestinationAreRejectedNotWrapped) {
  // 2^32 + 1 used to wrap to 1 through static_cast<int>, 2^32 to 0.
  EXPECT_EQ(ConfigErrorOf("{}", {"sim.substeps=4294967297"}),
            "test.json: sim.substeps: 4294967297 must be an integer in [1, 10000]");
  EXPECT_EQ(ConfigErrorOf("{}", {"sim.substeps=4294967296"}),
            "test.json: sim.substeps: 4294967296 must be an integer in [1, 10000]");
  EXPECT_EQ(ConfigErrorOf("{}", {"sim.substeps=18446744073709551615"}),
            "test.json: sim.substeps: 18446744073709551615 must be an integer in [1, 10000]");
  EXPECT_EQ(ConfigErrorOf("{}", {"sim.substeps=0"}),
            "test.json: sim.substeps: 0 must be an integer in [1, 10000]");
  EXPECT_TRUE(Contains(ConfigErrorOf("{}", {"controller.geso_order=4294967297"}),
                       "controller.geso_order: 4294967297 must be an integer in [1, 64]"));
  EXPECT_TRUE(
      Contains(ConfigErrorOf(R"({"disturbance": [{"type": "waves", "components": 4294967297}]})"),
               "disturbance[0].components: 4294967297 must be an integer in [1, 100000]"));
  EXPECT_TRUE(Contains(ConfigErrorOf(R"({"controller": {"type": "open_loop",
                                        "excitation": {"components": 4294967298}}})"),
                       "controller.excitation.components: 4294967298 must be an integer in "
                       "[1, 100000]"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.global.evaluations=4294967297"}),
                       "tune.global.evaluations: 4294967297 must be an integer in [0, 100000000]"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.local.evaluations=-4294967295"}),
                       "tune.local.evaluations: -4294967295 must be an integer in [0, 100000000]"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.threads=4294967297"}),
                       "tune.threads: 4294967297 must be an integer in [0, 1024]"));
  EXPECT_TRUE(Contains(BenchErrorOf({"threads=4294967297"}),
                       "b.json: threads: 4294967297 must be an integer in [0, 1024]"));
  EXPECT_EQ(IdentErrorOf({"solver.max_iterations=4294967297"}),
            "i.json: solver.max_iterations: 4294967297 must be an integer in [1, 1000000]");
  EXPECT_TRUE(Contains(IdentErrorOf({"solver.threads=9223372036854775808"}),
                       "solver.threads: 9223372036854775808 must be an integer in [1, 1024]"));
  // A caller that gives no maximum still cannot wrap: the int range is
  // the default bound.
  const JsonReader r("x.json");
  const nlohmann::json big = 4294967297LL;
  EXPECT_EQ(ErrorFrom([&] {
              r.Integer(JsonNode{&big, JsonPath().Key("n")}, 1, 1);
            }),
            "x.json: n: 4294967297 is too large: must be an integer in [1, 2147483647]");
  // In range: kept exactly.
  EXPECT_EQ(
      LoadConfigText("{}", "test.json", ".", Sets{"sim.substeps=10000"}).scenario.sim.substeps,
      10000);
}

// ---- nesting depth and the duplicate-key check ------------------------------

std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(JsonDepth, SixtyFourLevelsAreAcceptedSixtyFiveAreNot) {
  EXPECT_NO_THROW(ParseJsonStrict(Nested(kMaxJsonDepth), "d.json"));
  EXPECT_EQ(ErrorFrom([] { ParseJsonStrict(Nested(kMaxJsonDepth + 1), "d.json"); }),
            "d.json:1:65: invalid JSON: arrays and objects nested deeper than 64 levels");
  // Objects count as levels too, and the position skips brackets in strings.
  std::string objects = "{\"[[\": 1, \"a\":\n";
  for (int i = 1; i < kMaxJsonDepth; ++i) objects += "{\"a\":";
  objects += "{}";
  EXPECT_TRUE(Contains(ErrorFrom([&] { ParseJsonStrict(objects, "o.json"); }),
                       "o.json:2:" + std::to_string(5 * (kMaxJsonDepth - 1) + 1) +
                           ": invalid JSON: arrays and objects nested deeper than 64 levels"));
}

TEST(JsonDepth, HostileDocumentsFailAtTheLimit) {
  // 100 KB of '[' (a syntax error only at its end) and a valid 40k-deep
  // document: both stop at the 65th level, before any quadratic work.
  EXPECT_EQ(ConfigErrorOf(std::string(100000, '[')),
            "test.json:1:65: invalid JSON: arrays and objects nested deeper than 64 levels");
  EXPECT_EQ(ConfigErrorOf("{\"sim\": " + Nested(40000) + "}"),
            "test.json:1:72: invalid JSON: arrays and objects nested deeper than 64 levels");
}

TEST(JsonDepth, DuplicateKeysAreStillNamedByTheirFullPath) {
  // 31 objects and 31 arrays around the one with the duplicate: 63 levels.
  std::string deep;
  for (int i = 0; i < 31; ++i) deep += "{\"k\": [";
  deep += "{\"x\": 1, \"x\": 2}";
  for (int i = 0; i < 31; ++i) deep += "]}";
  std::string path;
  for (int i = 0; i < 31; ++i) path += (i ? ".k[0]" : "k[0]");
  EXPECT_EQ(ErrorFrom([&] { ParseJsonStrict(deep, "d.json"); }),
            "d.json: " + path + ".x: duplicate key \"x\"");
  EXPECT_EQ(ErrorFrom([] { ParseJsonStrict(R"({"a": [1, {"b": 1, "b": 2}]})", "d.json"); }),
            "d.json: a[1].b: duplicate key \"b\"");
}

// ---- a variant is tuned once ----------------------------------------------------

TEST(DuplicateVariants, AreErrorsInTheConfigAndOnTheCommandLine) {
  EXPECT_EQ(TuneErrorOf({R"(tune.variants=["LESO","HESO","LESO"])"}),
            "tune.json: tune.variants[2]: \"LESO\" is listed twice (also [0])");
  EXPECT_EQ(ErrorFrom([] { ParseVariantList("HESO,NHESO,HESO"); }),
            "--variants: \"HESO\" is listed twice in \"HESO,NHESO,HESO\"");
  EXPECT_EQ(ParseVariantList("HESO,NHESO").size(), 2u);
}

// ---- null is "not given" only for an object member ----------------------------

TEST(NullElements, AreErrorsNamingTheElement) {
  const std::string rule =
      "null is not allowed as an array element (null means \"not given\" only for an object "
      "member)";
  EXPECT_EQ(TuneErrorOf({R"(tune.variants=[null,"HESO",null])"}),
            "tune.json: tune.variants[0]: " + rule);
  EXPECT_EQ(ErrorFrom([&] {
              LoadBenchConfigText(
                  R"({"base": {"sim": {"T": 2}}, "scenarios": [{"name": "a"}],
                      "studies": {"discretization": {"scenario": "a", "Ts": [null]}}})",
                  "b.json", ".", {}, nullptr);
            }),
            "b.json: studies.discretization.Ts[0]: " + rule);
  EXPECT_EQ(ConfigErrorOf(R"({"controller": {"omegad": [1, null, 2]}})"),
            "test.json: controller.omegad[1]: " + rule);
  EXPECT_EQ(ConfigErrorOf(R"({"controller": {"omegad": [[1], [null], [2]]}})"),
            "test.json: controller.omegad[1][0]: " + rule);
  EXPECT_EQ(TuneErrorOf({R"(tune.scenarios=[{"set": [null]}])"}),
            "tune.json: tune.scenarios[0].set[0]: " + rule);
  EXPECT_EQ(IdentErrorOf({R"(channels=["x", null])"}), "i.json: channels[1]: " + rule);
  // A null member is still "not given".
  const LoadedConfig c =
      LoadConfigText(R"({"sim": {"T": null, "substeps": null}})", "test.json", ".");
  EXPECT_EQ(c.scenario.sim.T, SimOptions().T);
  EXPECT_EQ(c.scenario.sim.substeps, SimOptions().substeps);
}

// ---- --set: paths and values --------------------------------------------------

TEST(SetSyntax, MalformedPathsAreRejectedNamingTheArgument) {
  const auto error = [](const std::string& a) { return ErrorFrom([&] { ParseOverride(a); }); };
  EXPECT_EQ(error("disturbance[0.amplitude=1"),
            "--set disturbance[0.amplitude=1: '[' without ']' at character 12 of the path "
            "\"disturbance[0.amplitude\"");
  EXPECT_EQ(error("disturbance[0]]]].amplitude=1"),
            "--set disturbance[0]]]].amplitude=1: ']' without '[' at character 15 of the path "
            "\"disturbance[0]]]].amplitude\"");
  EXPECT_TRUE(Contains(error("disturbance[x].amplitude=1"), "\"x\" is not an array index"));
  EXPECT_TRUE(Contains(error("disturbance[].amplitude=1"), "\"\" is not an array index"));
  EXPECT_TRUE(Contains(error("disturbance[0]x=1"), "expected '.' or '['"));
  EXPECT_TRUE(Contains(error("sim.=1"), "--set sim.=1: empty segment in path \"sim.\""));
  EXPECT_TRUE(Contains(error(".sim=1"), "empty segment"));
  EXPECT_TRUE(Contains(error("a]=1"), "']' without '['"));
  // The spellings that are meant to work still do.
  EXPECT_EQ(ParseOverride("disturbance[0].amplitude[2]=1").target.str(),
            "disturbance[0].amplitude[2]");
  EXPECT_EQ(ParseOverride("disturbance.0.amplitude=1").target.str(), "disturbance[0].amplitude");
  EXPECT_EQ(ParseOverride("controller.omegad[1][0]=1").target.str(), "controller.omegad[1][0]");
}

TEST(SetSyntax, ValuesAreParsedAsStrictlyAsAFile) {
  EXPECT_EQ(ConfigErrorOf("{}", {R"(sim={"T":50,"T":20})"}),
            R"(--set sim={"T":50,"T":20}: sim.T: duplicate key "T")");
  EXPECT_TRUE(
      Contains(ConfigErrorOf("{}", {"sim.T=" + Nested(70)}), "nested deeper than 64 levels"));
  // Text that is not JSON is still a string.
  EXPECT_EQ(LoadConfigText("{}", "test.json", ".", Sets{"controller.observer=GESO"})
                .scenario.controller.adrc.observer,
            ObserverKind::kGeso);
}

// ---- cost weights that would overflow the cost ----------------------------------

TEST(CostWeights, WeightsWhoseCostOverflowsAreRejected) {
  EXPECT_EQ(TuneErrorOf({"tune.Q=1e308"}),
            "tune.json: tune.Q: 1e+308 must be <= 1e12 (a larger weight overflows the cost)");
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.Q=[1, 1e13, 1]"}), "tune.Q[1]: 1e+13 must be <= 1e12"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.R=1e200"}), "tune.R: 1e+200 must be <= 1e12"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.weights.error=1e300"}), "tune.weights.error: 1e+300"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.weights.effort=1e300"}), "tune.weights.effort"));
  EXPECT_TRUE(Contains(TuneErrorOf({"tune.weights.rate=1e300"}), "tune.weights.rate"));
  EXPECT_TRUE(
      Contains(TuneErrorOf({"tune.penalty=1e308"}), "tune.penalty: 1e+308 must be <= 1e30"));
  const TuneConfig ok = LoadTuneConfigText("{}", "tune.json", ".", Sets{"tune.Q=1e12"});
  EXPECT_EQ(ok.cost.Q[2], 1e12);
}

// ---- CSV: header check, BOM, directories; control characters -------------------

TEST(CsvInput, DuplicateColumnInAHugeHeaderIsFoundInLinearTime) {
  constexpr int kColumns = 200000;
  std::string header;
  for (int i = 0; i < kColumns; ++i) header += (i ? ",c" : "c") + std::to_string(i);
  header += ",c2\n";
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = ErrorFrom([&] { CsvTable::Parse(header, "wide.csv"); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(msg, "wide.csv:1: column name \"c2\" appears twice in the header (columns 3 and " +
                     std::to_string(kColumns + 1) + ")");
  // Pairwise comparison needs 2e10 of them (minutes); a hash set needs
  // well under a second even on a loaded machine.
  EXPECT_LT(seconds, 10.0);
}

TEST(CsvInput, ByteOrderMarkIsSkippedAsInJson) {
  const CsvTable t = CsvTable::Parse("\xEF\xBB\xBFt,x\n0,1\n", "bom.csv");
  EXPECT_EQ(t.header()[0], "t");
  EXPECT_EQ(t.Numeric("t"), std::vector<double>{0.0});
  // A whole identification log with one, as a spreadsheet exports it.
  std::string log = "\xEF\xBB\xBFt,x,y,psi,tau_x,tau_y,tau_n\n";
  for (int k = 0; k < 5; ++k) log += std::to_string(0.1 * k) + ",0,0,0,1,1,1\n";
  EXPECT_EQ(ParseIdentificationLog(log, "bom.csv", {}).t.size(), 5u);
  // Only at the very start: elsewhere it is part of a cell.
  EXPECT_TRUE(Contains(ErrorFrom([] {
                         CsvTable::Parse(
                             "t\n\xEF\xBB\xBF"
                             "1\n",
                             "b.csv")
                             .Numeric("t");
                       }),
                       "is not a number"));
}

TEST(CsvInput, ADirectoryIsNamedAsOne) {
  TempDir dir;
  EXPECT_EQ(ErrorFrom([&] { CsvTable::ReadFile(dir.path().string()); }),
            dir.path().string() + ": is a directory, not a CSV file");
  EXPECT_EQ(ErrorFrom([&] { ReadIdentificationLog(dir.path().string(), {}); }),
            dir.path().string() + ": is a directory, not a CSV file");
  EXPECT_EQ(ErrorFrom([&] { CsvTable::ReadFile((dir.path() / "none.csv").string()); }),
            (dir.path() / "none.csv").string() + ": cannot open file: No such file or directory");
}

TEST(ControlCharacters, AreEscapedSoTheMessageIsWhole) {
  const std::string msg = ConfigErrorOf("{\"sim\": {\"T\\u0000x\": 1}}");
  EXPECT_EQ(msg,
            "test.json: unknown key \"T\\u0000x\" in sim (valid keys: T, Ts, substeps, "
            "error_bound, velocity_bound, initial_state, steady_start)");
  EXPECT_EQ(std::strlen(msg.c_str()), msg.size());  // what() as a C string is all of it
  EXPECT_EQ(std::string(CsvError(std::string("a\nb\x01", 4)).what()), "a\\nb\\u0001");
  // A --set value that is not JSON may hold any bytes; showing it must
  // not throw (nlohmann's dump() rejects invalid UTF-8 by default).
  EXPECT_TRUE(Contains(ConfigErrorOf("{}", {"controller.observer=\xff"}),
                       "controller.observer: \"\xEF\xBF\xBD\" is not one of"));
  EXPECT_TRUE(
      Contains(ErrorFrom([] { CsvTable::Parse(std::string("t,x\0y,x\0y\n", 10), "n.csv"); }),
               "column name \"x\\u0000y\" appears twice"));
}

// ---- relative file names: the shell's folder for --set, the file's otherwise -----

TEST(FileAnchors, SetPathsResolveAgainstTheWorkingDirectory) {
  TempDir dir;
  const std::string hull_in_cwd = R"({"params": {"m11": 7}})";
  const std::string hull_beside = R"({"params": {"m11": 9}})";
  dir.Write("cwd/hull.json", hull_in_cwd);
  dir.Write("conf/hull.json", hull_beside);
  const fs::path config =
      dir.Write("conf/c.json", R"({"vessel": {"params_file": "hull.json"}, "sim": {"T": 1}})");
  ScopedCwd cwd(dir.path() / "cwd");
  // In the file: beside the file.
  EXPECT_EQ(LoadConfigFile(config.string()).scenario.nominal[0], 9.0);
  // On the command line: where the user typed it, however the file spells it.
  EXPECT_EQ(
      LoadConfigFile(config.string(), Sets{"vessel.params_file=hull.json"}).scenario.nominal[0],
      7.0);
  const Sets whole = {R"(vessel={"params_file": "hull.json"})"};
  EXPECT_EQ(LoadConfigFile(config.string(), whole).scenario.nominal[0], 7.0);
  // The same for input_csv; the resolved config records the absolute path.
  dir.Write("cwd/in.csv", "t,tau_x,tau_y,tau_n\n0,1,2,3\n1,1,2,3\n");
  const LoadedConfig open = LoadConfigFile(
      config.string(), Sets{"controller.type=open_loop", "controller.input_csv=in.csv"});
  EXPECT_EQ(fs::path(open.resolved["controller"]["input_csv"].get<std::string>()),
            (dir.path() / "cwd" / "in.csv").lexically_normal());
  // A tune scenario's `set` is in the file: beside the file again.
  const fs::path tune = dir.Write(
      "conf/t.json",
      R"({"tune": {"scenarios": [{"name": "s", "set": ["vessel.params_file=hull.json"]}]}})");
  const TuneConfig t = LoadTuneConfigFile(tune.string(), Sets{"vessel.params_file=hull.json"});
  EXPECT_EQ(t.base.scenario.nominal[0], 7.0);
  EXPECT_EQ(t.scenarios[0].scenario.nominal[0], 9.0);
  // Unless the scenario list itself came from the command line.
  const Sets list = {R"(tune.scenarios=[{"name": "s", "set": ["vessel.params_file=hull.json"]}])"};
  EXPECT_EQ(LoadTuneConfigFile(tune.string(), list).scenarios[0].scenario.nominal[0], 7.0);
}

TEST(FileAnchors, AMissingHullFileIsNamedByKeyAndKind) {
  TempDir dir;
  ScopedCwd cwd(dir.path());
  const std::string msg = ConfigErrorOf("{}", {"vessel.params_file=x.json"});
  EXPECT_EQ(msg, "test.json: vessel.params_file: " + (dir.path() / "x.json").string() +
                     ": cannot open the hull file: No such file or directory");
  fs::create_directory(dir.path() / "d.json");
  EXPECT_TRUE(Contains(ConfigErrorOf("{}", {"vessel.params_file=d.json"}),
                       "d.json: is a directory, not a hull file"));
}

}  // namespace
}  // namespace usvtune
