// WriteBenchLogCsv (io/bench/bench_report_writer.h) copies a number's text
// instead of formatting it again when it has the bits of the same column
// in the previous row or, for the measured pose, of the true pose in the
// same row. The file must stay the plain join of std::to_chars of every
// number (NaN as "nan"), byte for byte: the oracle here formats each
// number on its own. The samples are drawn so that every copy path is
// taken often and each trap around it too: repeats across rows and
// across x/x_meas, 0 against -0 (equal values, different text), NaN,
// values that change in the last bit only, and more rows than one of the
// writer's 512-row blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/bench/bench_report_writer.h"
#include "io/run_log_writer.h"

namespace usvtune {
namespace {

std::string Text(double x) {
  if (std::isnan(x)) return "nan";
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

std::string ExpectedCsv(const std::vector<StepSample>& samples) {
  std::string out = BenchLogHeader() + "\n";
  for (const StepSample& s : samples) {
    const RunLogRow row = ToRunLogRow(s);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ',';
      out += Text(row[c]);
    }
    for (const Eigen::Vector3d* v : {&s.f, &s.p_hat, &s.v_hat})
      for (int i = 0; i < 3; ++i) {
        out += ',';
        out += Text((*v)[i]);
      }
    out += '\n';
  }
  return out;
}

// Every double of a sample, in the order ToRunLogRow and the bench columns
// read them, so that a test can set them one by one.
std::vector<double*> Fields(StepSample& s) {
  std::vector<double*> f = {&s.t};
  for (int i = 0; i < 6; ++i) f.push_back(&s.x[i]);
  for (Eigen::Vector3d* v :
       {&s.ref.r, &s.tau_b, &s.tau_w, &s.f_hat, &s.y, &s.f, &s.p_hat, &s.v_hat})
    for (int i = 0; i < 3; ++i) f.push_back(&(*v)[i]);
  return f;
}

TEST(BenchLogCsv, CopiedTextIsTheTextOfEachNumber) {
  std::mt19937_64 rng(3);
  const double kPool[] = {0.0,
                          -0.0,
                          0.1,
                          20.0,
                          -20.0,
                          1e-300,
                          0.09999833334166665,
                          1e+16,
                          0.0001,
                          0.001,
                          1.0 / 3,
                          std::numeric_limits<double>::quiet_NaN()};
  std::uniform_int_distribution<int> pick(0, std::size(kPool) - 1);
  std::uniform_real_distribution<double> uniform(-30.0, 30.0);
  std::uniform_int_distribution<int> action(0, 9);
  std::vector<StepSample> samples(1500);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    std::vector<double*> now = Fields(samples[k]);
    for (std::size_t c = 0; c < now.size(); ++c) {
      const int a = action(rng);
      if (k > 0 && a < 4) {
        *now[c] = *Fields(samples[k - 1])[c];  // unchanged since the last row
      } else if (k > 0 && a == 4) {
        // The last bit changed: the same text length, another text.
        *now[c] = std::nextafter(*Fields(samples[k - 1])[c], 1e300);
      } else if (a < 8) {
        *now[c] = kPool[pick(rng)];
      } else {
        *now[c] = uniform(rng);
      }
    }
    // The measured pose: often the true one, sometimes its opposite-signed
    // zero (== but another text).
    for (int i = 0; i < 3; ++i) {
      const int a = action(rng);
      if (a < 5) samples[k].y[i] = samples[k].x[i];
      if (a == 5) samples[k].x[i] = 0.0, samples[k].y[i] = -0.0;
      if (a == 6) samples[k].x[i] = -0.0, samples[k].y[i] = 0.0;
    }
  }
  std::ostringstream out;
  WriteBenchLogCsv(samples, out);
  const std::string got = out.str();
  const std::string expected = ExpectedCsv(samples);
  ASSERT_EQ(got.size(), expected.size());
  // Where the first difference is, if any (the whole text is 400 kB).
  const auto first_difference = std::mismatch(expected.begin(), expected.end(), got.begin()).first;
  const std::size_t at = static_cast<std::size_t>(first_difference - expected.begin());
  EXPECT_EQ(at, expected.size()) << "from \"" << expected.substr(at, 40) << "\" the log has \""
                                 << got.substr(at, 40) << "\"";
}

}  // namespace
}  // namespace usvtune
