// The C header of `usvtune export --format c-header`, read back by a
// compiler: CMake generates it from configs/paper.json at build time (the
// real command), c_header_check.c compiles it as C99 with -Werror, creates
// the controller through the C API and prints τ, f̂ of a fixed sequence.
// Here the same sequence runs through the JSON export of the same config,
// read by the controller file reader into AdrcController<double>. The C
// API wraps that same class in double and both files hold the same doubles
// (17 significant digits and the shortest round-trip text both read back
// exactly), so the outputs must be equal, not merely close.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "io/export/controller_file_reader.h"
#include "runtime/adrc_controller.h"
#include "testing/cli_test_util.h"

namespace usvtune {
namespace {

using testing::CliTest;

class ExportCHeader : public CliTest {};

// Runs `program`, returns its stdout (empty and a failure on a bad status).
std::string RunProgram(const std::string& program, const std::string& out_file) {
  const std::string cmd = "'" + program + "' > '" + out_file + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << cmd;
  return testing::Slurp(out_file);
}

TEST_F(ExportCHeader, CompiledCProgramStepsLikeTheJsonExport) {
#ifndef USVTUNE_C_HEADER_CHECK
  GTEST_SKIP() << "c_header_check is not built";
#else
  const std::string config = std::string(USVTUNE_SOURCE_DIR) + "/configs/paper.json";
  const testing::CliResult r =
      Run({"export", "--config", config, "--format", "json", "--out", "ctl.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  runtime::AdrcController<double> controller(LoadControllerFile(Work("ctl.json").string()).params);

  std::istringstream c_out(RunProgram(USVTUNE_C_HEADER_CHECK, Work("c.txt").string()));
  int rows = 0;
  double tau_max = 0.0;
  for (int k = 0; k < 3000; ++k, ++rows) {
    // FixedSequence(): keep in step with c_header_check.c.
    const double t = k * 0.01;
    const double ref[3] = {0.5 * t, 10.0 * std::sin(0.05 * t), 0.1};
    const double rd[3] = {0.5, 0.5 * std::cos(0.05 * t), 0.0};
    const double rdd[3] = {0.0, -0.025 * std::sin(0.05 * t), 0.0};
    const double y[3] = {ref[0] + 0.02 * std::sin(1.3 * t), ref[1] + 0.03 * std::cos(0.7 * t) - 0.5,
                         ref[2] + 0.01 * std::sin(2.1 * t)};
    double tau[3];
    controller.Step(y, ref, rd, rdd, tau);
    for (const double v : tau) tau_max = std::max(tau_max, std::abs(v));
    double c[6];
    for (double& v : c) ASSERT_TRUE(c_out >> v) << "the C program stopped at step " << k;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(c[i], tau[i]) << "τ " << i << " at step " << k;
      ASSERT_EQ(c[3 + i], controller.disturbance(i)) << "f̂ " << i << " at step " << k;
    }
  }
  EXPECT_EQ(rows, 3000);
  // The sequence exercised the law (a zero τ would compare equal trivially).
  EXPECT_GT(tau_max, 1.0);
#endif
}

}  // namespace
}  // namespace usvtune
