// The `simulate --out` log and the bench logs print each double in the
// shortest form that reads back to it (io/shortest_number.h). The oracle
// is independent of std::to_chars: strtod must give the identical double
// (bit for bit, so -0 keeps its sign), and the text must have no more
// significant digits and characters than the shortest %.*e that printf
// (correctly rounded) needs to give that double back, for every
// number of whole logs (a stable closed loop, an unstable one, an open-loop
// run) and for a sample of awkward values: subnormals, the extremes,
// negative zero, integers, 0.1, and random bit patterns.
#include "io/run_log_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"
#include "io/shortest_number.h"

namespace usvtune {
namespace {

// The significant digits of a decimal as printed ("-1.25e-07" → 3,
// "100" → 1, "0.001" → 1, "0" → 0): the mantissa without sign, point,
// leading and trailing zeros.
int SignificantDigits(const std::string& text) {
  std::string digits;
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  const auto last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

bool SameDouble(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The fewest significant digits p with which printf's correctly rounded
// %.*e reads back to x, and that scientific text.
std::string ShortestScientific(double x) {
  char buf[64];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*e", p - 1, x);
    if (SameDouble(std::strtod(buf, nullptr), x)) return buf;
  }
  ADD_FAILURE() << "17 digits did not round-trip";
  return buf;
}

// Checks one printed number against the value it stands for.
void ExpectShortestRoundTrip(const std::string& text, double x) {
  SCOPED_TRACE(text);
  char* end = nullptr;
  const double back = std::strtod(text.c_str(), &end);
  ASSERT_EQ(end, text.c_str() + text.size()) << "not one whole number";
  EXPECT_TRUE(SameDouble(back, x)) << "reads back as another double";
  if (!std::isfinite(x)) return;
  if (x == 0.0) {
    EXPECT_EQ(text, std::signbit(x) ? "-0" : "0");
    return;
  }
  // No longer than the shortest scientific form (which has the fewest
  // digits that read back: a decimal with fewer digits would be printf's
  // rounding to fewer digits, and ShortestScientific tried those).
  const std::string sci = ShortestScientific(x);
  EXPECT_LE(text.size(), sci.size()) << "longer than " << sci;
  const bool integer_fixed = text.find_first_of(".e") == std::string::npos;
  // A fixed-form integer prints all its integer digits (to_chars prefers
  // "1180591620717411303424" to the equally long "1.1805916207174113e+21"),
  // so only its length is minimal; any other text has the fewest digits.
  if (!integer_fixed) {
    EXPECT_EQ(SignificantDigits(text), SignificantDigits(sci)) << sci;
  }
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

std::string Streamed(const Scenario& s, long* rows) {
  std::ostringstream out;
  WriteRunLogHeader(out);
  RunLogStreamSink sink(out);
  Simulator(s).Run(sink);
  *rows = sink.rows();
  return out.str();
}

TEST(RunLogStreamSink, EveryNumberIsTheShortestRoundTrip) {
  Scenario stable = PaperScenario(ObserverKind::kHeso);
  stable.sim.T = 20.0;
  Scenario unstable = PaperScenario(ObserverKind::kGeso);  // leaves |e_ψ| ≤ π near 1.3 s
  unstable.sim.T = 5.0;
  Scenario open = PaperScenario(ObserverKind::kHeso);
  open.controller.type = ControllerOptions::Type::kOpenLoop;
  open.sim.T = 10.0;
  for (const Scenario* s : {&stable, &unstable, &open}) {
    RunLogRecorder recorded(s->sim.steps());
    Simulator(*s).Run(recorded);
    long rows = 0;
    std::istringstream log(Streamed(*s, &rows));
    ASSERT_EQ(static_cast<std::size_t>(rows), recorded.rows().size());
    std::string line;
    std::getline(log, line);
    std::string header;
    for (std::size_t i = 0; i < kRunLogHeader.size(); ++i)
      header.append(i ? "," : "").append(kRunLogHeader[i]);
    EXPECT_EQ(line, header);
    std::size_t r = 0;
    for (; std::getline(log, line); ++r) {
      ASSERT_LT(r, recorded.rows().size());
      const std::vector<std::string> cells = SplitCsvLine(line);
      ASSERT_EQ(cells.size(), static_cast<std::size_t>(kRunLogColumns)) << "row " << r;
      for (int c = 0; c < kRunLogColumns; ++c)
        ExpectShortestRoundTrip(cells[c], recorded.rows()[r][c]);
      if (HasFatalFailure() || HasNonfatalFailure()) FAIL() << "row " << r;
    }
    EXPECT_EQ(r, recorded.rows().size());
  }
  long rows = 0;
  Streamed(unstable, &rows);
  EXPECT_LT(rows, unstable.sim.steps() + 1);  // the premise: it stopped early
}

std::vector<double> AwkwardValues() {
  using L = std::numeric_limits<double>;
  std::vector<double> v = {-1.2345678901234567e-308,
                           L::denorm_min(),
                           -L::denorm_min(),
                           3 * L::denorm_min(),
                           L::min(),
                           std::nextafter(L::min(), 0.0),  // the largest subnormal
                           L::max(),
                           -L::max(),
                           L::quiet_NaN(),
                           -L::quiet_NaN(),
                           L::infinity(),
                           -L::infinity(),
                           0.0,
                           -0.0,
                           0.1,
                           0.3,
                           1.0 / 3.0,
                           1.0,
                           -20.0,
                           100.0,
                           123456789.0,
                           9007199254740992.0,  // 2^53
                           9007199254740993.0,  // rounds to 2^53
                           1e21,
                           1e22,
                           1e23,
                           5e-324,
                           0.05,
                           2.5e-5,
                           299792458.0};
  // Random bit patterns (fixed seed): every exponent and mantissa.
  std::mt19937_64 rng(12);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    v.push_back(x);
  }
  return v;
}

TEST(ShortestNumber, AwkwardValuesRoundTripShortest) {
  for (double x : AwkwardValues()) {
    char buf[kShortestNumberRoom];
    const std::string text(buf, WriteShortestNumber(buf, x));
    ASSERT_LE(text.size(), kShortestNumberChars);
    if (std::isnan(x)) {
      EXPECT_EQ(text, "nan");  // one spelling for every NaN
      continue;
    }
    ExpectShortestRoundTrip(text, x);
    if (HasFailure()) FAIL() << "first failing value " << text;
  }
}

TEST(RunLogStreamSink, WidestRowFits) {
  RunLogRow row;
  row.fill(-1.2345678901234567e-308);  // 17 digits, a sign and a 3-digit exponent
  char buf[kRunLogRowChars];
  const std::size_t n = FormatRunLogRow(row, buf);
  // 22 numbers of 24 characters, 21 commas and the newline.
  EXPECT_EQ(n, kRunLogColumns * (kShortestNumberChars + 1));
  for (const std::string& cell : SplitCsvLine(std::string(buf, n - 1)))
    ExpectShortestRoundTrip(cell, row[0]);
}

}  // namespace
}  // namespace usvtune
