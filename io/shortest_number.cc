// The shortest round-trip decimal of a double, laid out byte for byte as
// std::to_chars(first, last, x) lays it out ([charconv.to.chars] p2: the
// shortest digits, the closest of them to x, in fixed or scientific form,
// whichever is shorter, fixed on a tie).
//
// The digits come from Dragonbox (Jeon 2020, in libfmt as
// fmt::detail::dragonbox::to_decimal): the same specification as the Ryu
// that libstdc++ runs (the shortest significand s and exponent e with
// s·10^e inside x's rounding interval, the closest to x, ties to even s).
// The whole conversion is ≈ 1.2× faster than libstdc++'s to_chars on the
// bench logs' numbers (benchmarks/RESULTS.md "h3-logfmt"). The layout below
// is ours; it is tested against std::to_chars on random bit patterns and on
// the awkward cases (tests/shortest_number_test.cc).
#include "io/shortest_number.h"

// Only to_decimal is used, compiled into this file (header-only mode): no
// fmt library is linked and no fmt header is seen by the users of
// usvtune_io. fmt::detail is not a stable API: written against Debian's
// fmt 9.1; a change would fail to compile or fail the test.
#define FMT_HEADER_ONLY
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

static_assert(FMT_VERSION >= 80000, "fmt::detail::dragonbox::to_decimal is in fmt 8 and later");

namespace usvtune {
namespace {

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr std::uint64_t kPow10[] = {1ull,
                                    10ull,
                                    100ull,
                                    1000ull,
                                    10000ull,
                                    100000ull,
                                    1000000ull,
                                    10000000ull,
                                    100000000ull,
                                    1000000000ull,
                                    10000000000ull,
                                    100000000000ull,
                                    1000000000000ull,
                                    10000000000000ull,
                                    100000000000000ull,
                                    1000000000000000ull,
                                    10000000000000000ull,
                                    100000000000000000ull,
                                    1000000000000000000ull};

// The number of decimal digits of s ≥ 1 (s < 10^18): floor(log10(2)·bits)
// (1233/4096 ≈ log10 2) is the count or one more than it.
int DigitCount(std::uint64_t s) {
  const int bits = 64 - __builtin_clzll(s | 1);
  const int t = (bits * 1233) >> 12;
  return t - (s < kPow10[t]) + 1;
}

void WritePair(std::uint32_t v, char* out) { std::memcpy(out, kDigitPairs + 2 * v, 2); }

// The 8 digits of v < 10^8, leading zeros included: two independent 4-digit
// halves, each two pairs (short dependency chains, 32-bit divisions).
void WriteEightDigits(std::uint32_t v, char* out) {
  const std::uint32_t high = v / 10000;
  const std::uint32_t low = v % 10000;
  WritePair(high / 100, out);
  WritePair(high % 100, out + 2);
  WritePair(low / 100, out + 4);
  WritePair(low % 100, out + 6);
}

// Writes the decimal digits of s so that the last one is at last[-1]:
// eight at a time while more than eight remain (a 17-digit significand
// is two 64-bit divisions, not eight), then pairs.
void WriteDigitsEndingAt(std::uint64_t s, char* last) {
  while (s >= 100000000) {
    last -= 8;
    WriteEightDigits(static_cast<std::uint32_t>(s % 100000000), last);
    s /= 100000000;
  }
  auto v = static_cast<std::uint32_t>(s);
  while (v >= 100) {
    last -= 2;
    WritePair(v % 100, last);
    v /= 100;
  }
  if (v >= 10)
    WritePair(v, last - 2);
  else
    last[-1] = static_cast<char>('0' + v);
}

}  // namespace

char* WriteShortestNumber(char* first, double x) {
  if (std::isnan(x)) {
    std::memcpy(first, "nan", 3);
    return first + 3;
  }
  // ±inf, and |x| ≥ 2^53, where the fixed form of a large integer may need
  // digits beyond the shortest ones: left to to_chars (none in the logs).
  // Below 2^53 the spacing of doubles is at most 1, so the only integer in
  // x's rounding interval is x itself: an s·10^e with e ≥ 0 is x exactly,
  // and its fixed form is s followed by e zeros.
  constexpr double kTwo53 = 9007199254740992.0;
  if (!(std::fabs(x) < kTwo53)) return std::to_chars(first, first + kShortestNumberChars, x).ptr;
  char* p = first;
  if (std::signbit(x)) *p++ = '-';
  if (x == 0) {
    *p = '0';
    return p + 1;
  }
  const auto dec = fmt::detail::dragonbox::to_decimal(x);
  const std::uint64_t s = dec.significand;
  const int e = dec.exponent;  // |x| ≈ s·10^e, s without trailing zeros
  const int n = DigitCount(s);
  const int exp10 = n - 1 + e;  // the scientific exponent
  // d[.ddd]e±XX, the exponent with at least two digits (printf's %e); a
  // third one only below 1e-99 (here |x| < 2^53 < 1e16).
  const int scientific_chars = n + (n > 1) + 4 + (exp10 <= -100);
  // ddd000, ddd.ddd or 0.000ddd.
  const int fixed_chars = e >= 0 ? n + e : n + e > 0 ? n + 1 : 2 - e;
  if (fixed_chars <= scientific_chars) {
    if (e >= 0) {
      WriteDigitsEndingAt(s, p + n);
      std::memset(p + n, '0', static_cast<std::size_t>(e));
      return p + n + e;
    }
    if (n + e > 0) {
      // The digits one place to the right, then the integer part moved
      // back over the gap that takes the point.
      const int integer_digits = n + e;
      WriteDigitsEndingAt(s, p + n + 1);
      std::memmove(p, p + 1, static_cast<std::size_t>(integer_digits));
      p[integer_digits] = '.';
      return p + n + 1;
    }
    p[0] = '0';
    p[1] = '.';
    std::memset(p + 2, '0', static_cast<std::size_t>(-e - n));
    WriteDigitsEndingAt(s, p + 2 - e);
    return p + 2 - e;
  }
  WriteDigitsEndingAt(s, p + n + 1);
  p[0] = p[1];
  if (n > 1) {
    p[1] = '.';
    p += n + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = exp10 < 0 ? '-' : '+';
  unsigned a = static_cast<unsigned>(exp10 < 0 ? -exp10 : exp10);
  if (a >= 100) {
    *p++ = static_cast<char>('0' + a / 100);
    a %= 100;
  }
  std::memcpy(p, kDigitPairs + 2 * a, 2);
  return p + 2;
}

}  // namespace usvtune
