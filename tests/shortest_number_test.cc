// WriteShortestNumber (io/shortest_number.h) must give the bytes of
// std::to_chars(first, last, x) for every double but NaN (then "nan"): the
// logs keep their exact bytes when the formatter changes. The comparison is
// exact (the same characters), so there is no tolerance. The samples cover
// each branch of the layout: random bit patterns (every exponent, mostly
// 16-17 digits), random values in the logs' ranges (|x| ≤ 1e3 with short
// and long digit strings), integers (fixed ddd000 against d.ddde+XX),
// k·0.01 grids (the time column), powers of ten and their neighbours (the
// fixed/scientific boundary: 0.0001 against 1e-04, 1e+16), subnormals, the
// extremes, ±0, ±inf and the 2^53 border where the layout hands over to
// to_chars.
#include "io/shortest_number.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace usvtune {
namespace {

std::string Ours(double x) {
  char buf[kShortestNumberRoom];
  return std::string(buf, WriteShortestNumber(buf, x));
}

std::string Std(double x) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

double FromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// Counts the mismatches and reports the first few, so that one failure
// does not flood the log.
class Checker {
 public:
  void Check(double x) {
    if (std::isnan(x)) return;
    ++checked_;
    const std::string ours = Ours(x);
    const std::string expected = Std(x);
    if (ours != expected && ++failures_ <= 10)
      ADD_FAILURE() << "x = " << Std(x) << ": wrote \"" << ours << "\", to_chars \"" << expected
                    << "\"";
  }
  void CheckWithNeighbours(double x) {
    Check(x);
    Check(std::nextafter(x, 0.0));
    Check(std::nextafter(x, std::numeric_limits<double>::infinity()));
    Check(-x);
  }
  long checked() const { return checked_; }
  long failures() const { return failures_; }

 private:
  long checked_ = 0;
  long failures_ = 0;
};

TEST(ShortestNumber, NanIsNanWithoutSign) {
  EXPECT_EQ(Ours(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(Ours(-std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(ShortestNumber, SpecialValuesAsToChars) {
  Checker c;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (double x : {0.0, -0.0, kInf, -kInf, std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::epsilon(), 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0})
    c.CheckWithNeighbours(x);
  EXPECT_EQ(Ours(-0.0), "-0");
  EXPECT_EQ(c.failures(), 0);
}

TEST(ShortestNumber, PowersOfTenAndTheFormBoundary) {
  Checker c;
  // 10^k and its neighbours for every k a double reaches, and a few
  // mantissas at each k. For one digit the fixed form wins down to 0.001
  // (5 characters each way: the tie goes to fixed) but not at 0.0001
  // ("0.0001" is 6, "1e-04" 5), and up to 1e4 ("10000" against "1e+04");
  // more digits move both boundaries.
  for (int k = -324; k <= 308; ++k)
    for (double m : {1.0, 1.5, 2.5, 9.0, 1.25, 1.234567, 9.999999999999999, 1.2345678901234567})
      c.CheckWithNeighbours(m * std::pow(10.0, k));
  for (const char* text : {"0.0001", "1e-05", "0.00012", "0.000123456", "1e+15", "1e+16",
                           "123456789012345", "1234567890123456", "9007199254740991",
                           "9007199254740992", "9007199254740993", "4503599627370496.5"})
    c.CheckWithNeighbours(std::strtod(text, nullptr));
  EXPECT_EQ(Ours(0.001), "0.001");
  EXPECT_EQ(Ours(0.0001), "1e-04");
  EXPECT_EQ(Ours(10000.0), "10000");
  EXPECT_EQ(Ours(100000.0), "1e+05");
  EXPECT_EQ(Ours(0.00012), "0.00012");
  EXPECT_EQ(c.failures(), 0);
}

TEST(ShortestNumber, IntegersAndGrids) {
  Checker c;
  for (long i = -100000; i <= 100000; ++i) c.Check(static_cast<double>(i));
  // Powers of two up to 2^60 (the 2^53 border included) and their
  // neighbours, integers with trailing zeros.
  for (int k = 0; k <= 60; ++k) c.CheckWithNeighbours(std::ldexp(1.0, k));
  for (long i = 1; i <= 99999; i += 7) c.CheckWithNeighbours(static_cast<double>(i) * 1e9);
  // The time column t = k·Ts, as accumulated and as multiplied.
  double t = 0;
  for (int k = 0; k <= 100000; ++k) {
    c.Check(k * 0.01);
    c.Check(k / 100.0);
    c.Check(t);
    t += 0.01;
  }
  EXPECT_EQ(c.failures(), 0);
}

TEST(ShortestNumber, SubnormalsAsToChars) {
  Checker c;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100000; ++i) c.Check(FromBits(rng() & ((std::uint64_t{1} << 52) - 1)));
  for (std::uint64_t b = 1; b < 1000; ++b) c.Check(FromBits(b));
  EXPECT_EQ(c.failures(), 0);
}

TEST(ShortestNumber, RandomBitPatternsAsToChars) {
  Checker c;
  std::mt19937_64 rng(1);
  while (c.checked() < 2000000) c.Check(FromBits(rng()));
  EXPECT_EQ(c.failures(), 0);
}

TEST(ShortestNumber, RandomValuesInTheLogsRangesAsToChars) {
  Checker c;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> magnitude(-6.0, 3.0);
  std::uniform_int_distribution<int> digits(1, 17);
  for (int i = 0; i < 500000; ++i) {
    const double x = std::pow(10.0, magnitude(rng)) * (rng() % 2 ? 1 : -1);
    c.Check(x);
    // The same value cut to 1-17 significant digits: short decimals.
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*e", digits(rng) - 1, x);
    c.Check(std::strtod(buf, nullptr));
  }
  EXPECT_EQ(c.failures(), 0);
}

// The digits are split in vector lanes (io/shortest_number.cc): 10^8 off
// the top, then 10^4, 100 and 10 in each lane, each a multiply-shift that
// is exact only up to a bound. Integers below 2^53 are exact doubles whose
// shortest digits are their own, so 16-digit integers made of 4-digit
// blocks at the splits' edges (0000, 0001, 0099, 0100, 9999, ...) put each
// edge into each lane; the same digits scaled by 10^-k (15 significant
// digits read back exactly, so to_chars keeps them) reach the 0.000ddd,
// ddd.ddd and scientific forms.
TEST(ShortestNumber, DigitBlocksAtTheSplitEdgesAsToChars) {
  Checker c;
  constexpr long kBlocks[] = {0, 1, 9, 10, 99, 100, 999, 1000, 4369, 5000, 9990, 9999};
  for (const long a : kBlocks)
    for (const long b : kBlocks)
      for (const long d : kBlocks)
        for (const long f : {1L, 99L, 1000L, 9999L}) {
          // f·10^12 + a·10^8 + b·10^4 + d < 10^16 < 2^53: 13-16 digits.
          const long i = ((f * 10000 + a) * 10000 + b) * 10000 + d;
          c.CheckWithNeighbours(static_cast<double>(i));
          // Its first 15 digits with the point moved 1 to 22 places left.
          char buf[40];
          for (int k = 1; k <= 22; ++k) {
            std::snprintf(buf, sizeof buf, "%.14e", static_cast<double>(i) * std::pow(10.0, -k));
            c.Check(std::strtod(buf, nullptr));
          }
        }
  EXPECT_EQ(c.failures(), 0);
}

// The digits are stored as whole words at fixed offsets, so bytes past the
// text are scratch; nothing may be written before `first` or from first +
// kShortestNumberRoom on (the caller's neighbouring numbers). The values
// reach each form's farthest store: 16 integer digits and a fraction
// digit, 17-digit scientific forms with a sign and a 3-digit exponent,
// 0.000ddd with 17 digits, integers with 5 zeros, and random patterns.
TEST(ShortestNumber, WritesOnlyInsideItsRoom) {
  constexpr std::size_t kBefore = 32;
  std::vector<double> values = {1234567890123456.5,
                                -1234567890123456.5,
                                4503599627370495.5,
                                -1.2345678901234567e-308,
                                -1.2345678901234567e+15,
                                -0.00012345678901234567,
                                -0.0012345678901234567,
                                -12345e5,
                                -9e15,
                                -0.1,
                                1.0,
                                -std::numeric_limits<double>::denorm_min()};
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100000; ++i) values.push_back(FromBits(rng()));
  for (const double x : values) {
    char buf[kBefore + kShortestNumberRoom + 32];
    std::memset(buf, '#', sizeof buf);
    char* const end = WriteShortestNumber(buf + kBefore, x);
    ASSERT_LE(end - (buf + kBefore), static_cast<std::ptrdiff_t>(kShortestNumberChars));
    for (std::size_t i = 0; i < sizeof buf; ++i)
      if (i < kBefore || i >= kBefore + kShortestNumberRoom) {
        ASSERT_EQ(buf[i], '#') << "x = " << Std(x) << " wrote byte " << i - kBefore;
      }
  }
}

}  // namespace
}  // namespace usvtune
