// The streamed `simulate --out` log (RunLogStreamSink) is byte for byte the
// recorded rows printed with printf's %.17g (the log's documented format,
// which reads back to the same double), for a stable closed loop, an
// unstable one and an open-loop run, and for the widest numbers %.17g
// prints.
#include "io/run_log_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

// One row as printf prints it: the oracle, independent of std::to_chars.
std::string PrintfRow(const RunLogRow& row) {
  std::string line;
  char buf[40];
  for (int i = 0; i < kRunLogColumns; ++i) {
    if (i) line += ',';
    std::snprintf(buf, sizeof(buf), "%.17g", row[i]);
    line += buf;
  }
  return line + '\n';
}

std::string Recorded(const Scenario& s) {
  RunLogRecorder log(s.sim.steps());
  Simulator(s).Run(log);
  std::string out;
  for (std::size_t i = 0; i < kRunLogHeader.size(); ++i)
    out.append(i ? "," : "").append(kRunLogHeader[i]);
  out += '\n';
  for (const RunLogRow& row : log.rows()) out += PrintfRow(row);
  return out;
}

std::string Streamed(const Scenario& s, long* rows) {
  std::ostringstream out;
  WriteRunLogHeader(out);
  RunLogStreamSink sink(out);
  Simulator(s).Run(sink);
  *rows = sink.rows();
  return out.str();
}

TEST(RunLogStreamSink, SameBytesAsTheRecordedLog) {
  Scenario stable = PaperScenario(ObserverKind::kHeso);
  stable.sim.T = 20.0;
  Scenario unstable = PaperScenario(ObserverKind::kGeso);  // leaves |e_ψ| ≤ π near 1.3 s
  unstable.sim.T = 5.0;
  Scenario open = PaperScenario(ObserverKind::kHeso);
  open.controller.type = ControllerOptions::Type::kOpenLoop;
  open.sim.T = 10.0;
  for (const Scenario* s : {&stable, &unstable, &open}) {
    long rows = 0;
    const std::string streamed = Streamed(*s, &rows);
    const std::string recorded = Recorded(*s);
    EXPECT_EQ(streamed.size(), recorded.size());
    EXPECT_TRUE(streamed == recorded) << "the streamed log differs";
    EXPECT_EQ(rows + 1, static_cast<long>(std::count(recorded.begin(), recorded.end(), '\n')));
  }
  long rows = 0;
  Streamed(unstable, &rows);
  EXPECT_LT(rows, unstable.sim.steps() + 1);  // the premise: it stopped early
}

TEST(RunLogStreamSink, WidestNumbersFitAndMatch) {
  RunLogRow row;
  const double values[] = {-1.2345678901234567e-308,
                           -std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::quiet_NaN(),
                           -std::numeric_limits<double>::infinity(),
                           0.1,
                           -0.0};
  for (int i = 0; i < kRunLogColumns; ++i) row[i] = values[i % std::size(values)];
  char buf[kRunLogRowChars];
  const std::size_t n = FormatRunLogRow(row, buf);
  ASSERT_LE(n, kRunLogRowChars);
  EXPECT_EQ(std::string(buf, n), PrintfRow(row));
  // Every column at the widest %.17g form.
  row.fill(-1.2345678901234567e-308);
  const std::size_t widest = FormatRunLogRow(row, buf);
  EXPECT_EQ(widest, kRunLogColumns * 25u);
}

}  // namespace
}  // namespace usvtune
