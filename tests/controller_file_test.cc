// The controller file of `usvtune export --format json` read back by the
// runtime (io/export/controller_file_reader.h): the parameters come back
// bit for bit, and an AdrcController built from them reproduces the
// simulator's τ and f̂ on the paper scenario for all six variants in both
// forms; the exported matrices place every observer pole at e^{−ω0 Ts};
// and the reader rejects a wrong kind, version, key or size by JSON path.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "io/export/controller_file_reader.h"
#include "io/export/controller_json_writer.h"
#include "io/json_path.h"
#include "runtime/adrc_controller.h"
#include "testing/paper_on_reference.h"
#include "testing/test_util.h"
#include "testing/variant_forms.h"

namespace usvtune {
namespace {

using testing::AllVariantForms;
using testing::VariantForm;
using testing::VariantFormTestName;

// The paper scenario started on the reference, as runtime_test does: from
// the 10 m sway offset GESO, NGESO and NHESO leave the error bound within
// 2 s at the shipped gains (README), and every variant should be compared
// over the whole 100 s.
Scenario OnReference(const VariantForm& c) {
  Scenario s = testing::PaperScenarioOnReference(c.kind);
  s.controller.adrc.form = c.form;
  return s;
}

runtime::AdrcParams<double> Params(const Simulator& sim) {
  return AdrcRuntimeParams(sim.scenario(), {sim.design(0), sim.design(1), sim.design(2)});
}

std::string Export(const runtime::AdrcParams<double>& p) {
  return ControllerJsonText(p, ExportInfo{"paper.json", "HESO", std::nullopt, ""});
}

// Field by field, with ==: the shortest round-trip text gives back the
// same double, so any difference is a writer or reader defect.
void ExpectSameParams(const runtime::AdrcParams<double>& a, const runtime::AdrcParams<double>& b) {
  EXPECT_EQ(a.Ts, b.Ts);
  EXPECT_EQ(a.mapping, b.mapping);
  for (int c = 0; c < runtime::kChannels; ++c) {
    SCOPED_TRACE("channel " + std::to_string(c));
    const auto &x = a.channel[c], &y = b.channel[c];
    const auto &ox = x.observer, &oy = y.observer;
    EXPECT_EQ(ox.form, oy.form);
    ASSERT_EQ(ox.n, oy.n);
    for (int i = 0; i < runtime::kMaxStates; ++i) {
      EXPECT_EQ(ox.Bd[i], oy.Bd[i]) << "Bd " << i;
      EXPECT_EQ(ox.L[i], oy.L[i]) << "L " << i;
      for (int j = 0; j < runtime::kMaxStates; ++j)
        EXPECT_EQ(ox.Ad[i][j], oy.Ad[i][j]) << "Ad " << i << "," << j;
    }
    EXPECT_EQ(ox.output_index, oy.output_index);
    EXPECT_EQ(ox.p_index, oy.p_index);
    EXPECT_EQ(ox.v_index, oy.v_index);
    EXPECT_EQ(ox.f_index, oy.f_index);
    EXPECT_EQ(ox.integral, oy.integral);
    EXPECT_EQ(x.kp, y.kp);
    EXPECT_EQ(x.kd, y.kd);
    EXPECT_EQ(x.b0, y.b0);
    EXPECT_EQ(x.feedforward, y.feedforward);
    EXPECT_EQ(x.mass, y.mass);
    EXPECT_EQ(x.saturate, y.saturate);
    EXPECT_EQ(x.tau_max, y.tau_max);
    EXPECT_EQ(x.rate_limit, y.rate_limit);
    EXPECT_EQ(x.tau_rate_max, y.tau_rate_max);
  }
}

class ControllerFileRoundTrip : public ::testing::TestWithParam<VariantForm> {};

TEST_P(ControllerFileRoundTrip, ParametersComeBackBitForBit) {
  const Simulator sim(OnReference(GetParam()));
  const runtime::AdrcParams<double> p = Params(sim);
  const ControllerFile read = ReadControllerText(Export(p), "ctl.json");
  ExpectSameParams(read.params, p);
  EXPECT_EQ(read.source, "paper.json");
  // Writing the read parameters again gives the same bytes.
  EXPECT_EQ(Export(read.params), Export(p));
}

// The simulator's logged y_k and reference through a controller built from
// the file. Against a controller built from the designed parameters the
// results are identical (same parameters, same instructions). Against the
// simulator the only difference is that it takes cos/sin of ψ_meas from its
// plant step (≤ 1e-14 relative, plant_stepper.h) where the runtime's Step
// computes them: runtime_test's bound, 1e-12 of each channel's largest |τ|
// (|f̂|), applies.
TEST_P(ControllerFileRoundTrip, RuntimeFromTheFileReproducesTheSimulator) {
  const Scenario s = OnReference(GetParam());
  const Simulator sim(s);
  std::vector<StepSample> log;
  log.reserve(static_cast<std::size_t>(s.sim.steps()) + 1);
  const RunStatus st = sim.Run([&](const StepSample& x) { log.push_back(x); });
  ASSERT_TRUE(st.stable);
  const runtime::AdrcParams<double> designed = Params(sim);
  runtime::AdrcController<double> from_file(ReadControllerText(Export(designed), "c.json").params);
  runtime::AdrcController<double> direct(designed);
  constexpr double kRel = 1e-12;
  std::array<double, 3> tau_scale{}, f_scale{}, worst_tau{}, worst_f{};
  long identical = 0;
  for (const StepSample& x : log) {
    double a[3], b[3];
    from_file.Step(x.y.data(), x.ref.r.data(), x.ref.rd.data(), x.ref.rdd.data(), a);
    direct.Step(x.y.data(), x.ref.r.data(), x.ref.rd.data(), x.ref.rdd.data(), b);
    bool same = true;
    for (int i = 0; i < 3; ++i) {
      same &= a[i] == b[i] && from_file.disturbance(i) == direct.disturbance(i);
      tau_scale[i] = std::max(tau_scale[i], std::abs(x.tau_b[i]));
      f_scale[i] = std::max(f_scale[i], std::abs(x.f_hat[i]));
      worst_tau[i] = std::max(worst_tau[i], std::abs(a[i] - x.tau_b[i]));
      worst_f[i] = std::max(worst_f[i], std::abs(from_file.disturbance(i) - x.f_hat[i]));
    }
    identical += same;
  }
  EXPECT_EQ(identical, static_cast<long>(log.size())) << "file and designed controllers differ";
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(tau_scale[i], 0.0);
    EXPECT_LE(worst_tau[i], kRel * tau_scale[i]) << "channel " << i << " τ";
    EXPECT_LE(worst_f[i], kRel * f_scale[i]) << "channel " << i << " f̂";
  }
}

// The exported A_d, L, C give the observer error dynamics of SPEC §6:
// current e_k = (A_d − L C A_d) e_k−1, predictive e_k+1 = (A_d − L C) e_k,
// whose characteristic polynomial must be (z − β)^n with β = e^{−ω0 Ts}.
// Compared coefficient by coefficient (Faddeev–LeVerrier in long double,
// testing/test_util.h) norm-wise against (1 + β)^n, as eso_design_test
// does for the design itself: the file's numbers are the design's, so its
// 1e-9 bound holds, and a gain off by 1e-9 or an exported matrix of the
// other form would break it by O(1).
TEST_P(ControllerFileRoundTrip, ExportedMatricesPlaceThePolesAtExpMinusOmega0Ts) {
  const Scenario s = OnReference(GetParam());
  const Simulator sim(s);
  const runtime::AdrcParams<double> p = ReadControllerText(Export(Params(sim)), "c.json").params;
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE("channel " + std::to_string(c));
    const runtime::ObserverParams<double>& o = p.channel[c].observer;
    const int n = o.n;
    MatX<long double> Ad(n, n), LC = MatX<long double>::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) Ad(i, j) = o.Ad[i][j];
    for (int i = 0; i < n; ++i) LC(i, o.output_index) = o.L[i];
    const MatX<long double> id = MatX<long double>::Identity(n, n);
    const MatX<long double> err = o.form == runtime::ObserverForm::kCurrent
                                      ? MatX<long double>((id - LC) * Ad)
                                      : MatX<long double>(Ad - LC);
    const long double beta = std::exp(-static_cast<long double>(s.controller.adrc.omega0[c]) *
                                      static_cast<long double>(p.Ts));
    const std::vector<long double> got = testing::CharPoly(err);
    const std::vector<long double> want = testing::RepeatedRootPoly(n, beta);
    const long double scale = std::pow(1.0L + beta, static_cast<long double>(n));
    for (int k = 0; k <= n; ++k)
      EXPECT_TRUE(testing::RelNear(got[k], want[k], 1e-9L, scale)) << "coefficient of z^" << k;
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, ControllerFileRoundTrip,
                         ::testing::ValuesIn(AllVariantForms()), VariantFormTestName);

// The message of reading `text`, which must fail.
std::string ReadError(const std::string& text) {
  try {
    ReadControllerText(text, "ctl.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 200);
  return "";
}

std::string PaperText() { return Export(Params(Simulator(PaperScenario()))); }

// `text` with the first occurrence of `from` replaced by `to` (which must exist).
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(ControllerFileReader, RejectsAWrongKindOrVersion) {
  EXPECT_EQ(ReadError(R"({"variants": []})"),
            "ctl.json: kind: missing: expected \"usvtune.controller\" (a file written by usvtune "
            "export --format json)");
  EXPECT_NE(ReadError(Replace(PaperText(), "usvtune.controller", "usvtune.tuned"))
                .find("ctl.json: kind: \"usvtune.tuned\": expected"),
            std::string::npos);
  EXPECT_NE(ReadError(Replace(PaperText(), "\"version\": 1", "\"version\": 2"))
                .find("ctl.json: version: 2: this usvtune reads controller files of version 1"),
            std::string::npos);
}

TEST(ControllerFileReader, NamesTheJsonPathOfABadKeyOrSize) {
  const std::string text = PaperText();
  EXPECT_NE(ReadError(Replace(text, "\"kp\"", "\"Kp\""))
                .find("ctl.json: channels[0]: missing key \"kp\""),
            std::string::npos);
  EXPECT_NE(ReadError(Replace(text, "\"mapping\"", "\"extra\": 1, \"mapping\""))
                .find("ctl.json: unknown key \"extra\""),
            std::string::npos);
  // A Bd of n − 1 entries: drop its last entry.
  const std::size_t bd = text.find("\"Bd\": [");
  const std::size_t end = text.find(']', bd), comma = text.rfind(',', end);
  std::string short_bd = text;
  short_bd.erase(comma, end - comma);
  EXPECT_NE(ReadError(short_bd).find("ctl.json: channels[0].observer.Bd: has "), std::string::npos);
  EXPECT_NE(ReadError(Replace(text, "\"form\": \"current\"", "\"form\": \"fast\""))
                .find("ctl.json: channels[0].observer.form: \"fast\" must be"),
            std::string::npos);
  EXPECT_NE(
      ReadError(Replace(text, "\"b0\": 1", "\"b0\": 0")).find("channel[].b0: must be nonzero"),
      std::string::npos);
}

}  // namespace
}  // namespace usvtune
