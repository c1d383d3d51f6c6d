// The runtime's C API (runtime/usvtune_runtime.h): a C99 program
// (tests/runtime_c_api_check.c, built as C) steps the controller through it
// on a case this test writes from the C++ runtime, and must reproduce τ to
// 1e-12 relative. Both run the same AdrcController<double> on the same
// doubles (written with %.17g, which round-trips), so any difference is a
// conversion defect in the API, not rounding. Also the API's error codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "runtime/adrc_controller.h"
#include "runtime/usvtune_runtime.h"
#include "testing/paper_on_reference.h"
#include "testing/temp_dir.h"

namespace usvtune {
namespace {

struct Case {
  runtime::AdrcParams<double> params;
  std::vector<StepSample> log;
};

Case MakeCase(ObserverKind kind, ObserverForm form, bool limits) {
  Scenario s = testing::PaperScenarioOnReference(kind);
  s.controller.adrc.form = form;
  s.sim.T = 20.0;
  if (limits) {
    s.controller.tau_max = Eigen::Vector3d(8.0, 8.0, 5.0);
    s.controller.tau_rate_max = Eigen::Vector3d(80.0, 80.0, 50.0);
  }
  const Simulator sim(s);
  Case c;
  c.params = AdrcRuntimeParams(s, {sim.design(0), sim.design(1), sim.design(2)});
  sim.Run([&](const StepSample& x) { c.log.push_back(x); });
  return c;
}

// Writes the case file of runtime_c_api_check.c, with the C++ runtime's τ
// (times `tau_factor`, to check that the program sees a difference).
void WriteCase(const Case& c, const std::string& path, double tau_factor = 1.0) {
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  const auto& p = c.params;
  std::fprintf(f, "%.17g %d\n", p.Ts, p.mapping == runtime::InputMapping::kRotated ? 0 : 1);
  for (const auto& ch : p.channel) {
    const auto& o = ch.observer;
    std::fprintf(f, "%d %d %d %d %d %d %d %.17g %.17g %.17g %d %.17g %d %.17g %d %.17g\n",
                 o.form == runtime::ObserverForm::kCurrent ? 0 : 1, o.n, o.integral ? 1 : 0,
                 o.output_index, o.p_index, o.v_index, o.f_index, ch.kp, ch.kd, ch.b0,
                 ch.feedforward ? 1 : 0, ch.mass, ch.saturate ? 1 : 0, ch.tau_max,
                 ch.rate_limit ? 1 : 0, ch.tau_rate_max);
    for (int i = 0; i < o.n; ++i)
      for (int j = 0; j < o.n; ++j) std::fprintf(f, "%.17g ", o.Ad[i][j]);
    for (int i = 0; i < o.n; ++i) std::fprintf(f, "%.17g ", o.Bd[i]);
    for (int i = 0; i < o.n; ++i) std::fprintf(f, "%.17g ", o.L[i]);
    std::fprintf(f, "\n");
  }
  runtime::AdrcController<double> controller(p);
  std::fprintf(f, "%zu\n", c.log.size());
  for (const StepSample& x : c.log) {
    double tau[3];
    controller.Step(x.y.data(), x.ref.r.data(), x.ref.rd.data(), x.ref.rdd.data(), tau);
    const Eigen::Vector3d* v[4] = {&x.y, &x.ref.r, &x.ref.rd, &x.ref.rdd};
    for (const Eigen::Vector3d* e : v)
      for (int i = 0; i < 3; ++i) std::fprintf(f, "%.17g ", (*e)[i]);
    for (int i = 0; i < 3; ++i) std::fprintf(f, "%.17g ", tau_factor * tau[i]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

int RunC(const std::string& path) {
  const std::string cmd = std::string(USVTUNE_C_API_CHECK) + " " + path + " 1e-12";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RuntimeCApi, CProgramReproducesCppTau) {
  testing::TempDir dir;
  struct Variant {
    ObserverKind kind;
    ObserverForm form;
    bool limits;
  };
  for (const Variant& v : {Variant{ObserverKind::kHeso, ObserverForm::kCurrent, false},
                           Variant{ObserverKind::kNheso, ObserverForm::kPredictive, true},
                           Variant{ObserverKind::kNgeso, ObserverForm::kCurrent, true}}) {
    SCOPED_TRACE(ObserverName(v.kind));
    const Case c = MakeCase(v.kind, v.form, v.limits);
    const std::string path = (dir.path() / "case.txt").string();
    WriteCase(c, path);
    EXPECT_EQ(RunC(path), 0);
    // The check can fail: τ off by 1e-9 relative is a mismatch.
    WriteCase(c, path, 1.0 + 1e-9);
    EXPECT_EQ(RunC(path), 1);
  }
}

TEST(RuntimeCApi, ErrorCodes) {
  usvtune_rt_params p{};
  usvtune_rt* c = reinterpret_cast<usvtune_rt*>(&p);  // must be reset to NULL
  EXPECT_EQ(usvtune_rt_create(&p, &c), USVTUNE_RT_INVALID_PARAMS);
  EXPECT_EQ(c, nullptr);
  EXPECT_STREQ(usvtune_rt_validate(&p), "Ts: must be > 0");
  EXPECT_EQ(usvtune_rt_create(nullptr, &c), USVTUNE_RT_NULL_ARGUMENT);
  EXPECT_EQ(usvtune_rt_step(nullptr, nullptr, nullptr, nullptr, nullptr, nullptr),
            USVTUNE_RT_NULL_ARGUMENT);
  EXPECT_EQ(usvtune_rt_reset(nullptr), USVTUNE_RT_NULL_ARGUMENT);
  p.Ts = 0.01;
  p.mapping = 7;
  EXPECT_NE(usvtune_rt_validate(&p), nullptr);
  usvtune_rt_destroy(nullptr);
}

}  // namespace
}  // namespace usvtune
