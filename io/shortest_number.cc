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
// The full table of 10^k significands (9.9 KiB) instead of every 27th and a
// multiplication to recover the rest: 1.2× on the conversion (RESULTS.md).
#define FMT_USE_FULL_CACHE_DRAGONBOX 1
#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

static_assert(std::endian::native == std::endian::little,
              "the digit words are stored little-endian");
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

// The 8 digits of v < 10^8 as ASCII, leading zeros included, the first in
// the lowest byte (so that a little-endian store writes them in order).
// SWAR: two 4-digit halves in 32-bit lanes, split into pairs in 16-bit
// lanes, then into digits in bytes, each split a multiply-shift that is the
// exact quotient in its range ((x·10486) >> 20 = ⌊x/100⌋ for x < 43699,
// (x·103) >> 10 = ⌊x/10⌋ for x < 179) and no lane's product reaching the
// next lane. Registers only: the digits are stored once, where they go, and
// never read back (a wide load of narrow stores stalls store forwarding,
// which cost more than the digits did).
std::uint64_t EightDigits(std::uint32_t v) {
  const std::uint64_t halves = (v / 10000) | (std::uint64_t{v % 10000} << 32);
  const std::uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007Full;
  const std::uint64_t pairs = ((halves - hundreds * 100) << 16) | hundreds;
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000Full;
  const std::uint64_t digits = ((pairs - tens * 10) << 8) | tens;
  return digits | 0x3030303030303030ull;
}

void Store(char* out, std::uint64_t word) { std::memcpy(out, &word, sizeof word); }

// The 17 digits of t < 10^17, leading zeros included: the first one and two
// words of eight (`head`, `middle`, `tail`), the same work for every t.
struct SeventeenDigits {
  char head;
  std::uint64_t middle;  // digits 1–8
  std::uint64_t tail;    // digits 9–16
};

SeventeenDigits DigitsOf(std::uint64_t t) {
  constexpr std::uint64_t kTen16 = 10000000000000000ull;
  const std::uint64_t head = t / kTen16;
  const std::uint64_t rest = t - head * kTen16;
  return {static_cast<char>('0' + head), EightDigits(static_cast<std::uint32_t>(rest / 100000000)),
          EightDigits(static_cast<std::uint32_t>(rest % 100000000))};
}

void Store(char* out, const SeventeenDigits& d) {
  out[0] = d.head;
  Store(out + 1, d.middle);
  Store(out + 9, d.tail);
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
  const std::uint64_t s = dec.significand;  // < 10^17: at most 17 digits
  const int e = dec.exponent;               // |x| ≈ s·10^e, s without trailing zeros
  const int n = DigitCount(s);
  const int exp10 = n - 1 + e;  // the scientific exponent
  // s's digits first, then zeros: s·10^(17−n) written with 17 digits. Every
  // form below stores these fixed-size words at fixed offsets (the bytes
  // past the text are overwritten by what follows: kShortestNumberRoom).
  const SeventeenDigits d = DigitsOf(s * kPow10[17 - n]);
  // d[.ddd]e±XX, the exponent with at least two digits (printf's %e); a
  // third one only below 1e-99 (here |x| < 2^53 < 1e16).
  const int scientific_chars = n + (n > 1) + 4 + (exp10 <= -100);
  // ddd000, ddd.ddd or 0.000ddd.
  const int fixed_chars = e >= 0 ? n + e : n + e > 0 ? n + 1 : 2 - e;
  if (fixed_chars <= scientific_chars) {
    if (e >= 0) {
      // s and e zeros: d has 17 − n ≥ e + 1 of them, as n + e ≤ 16
      // (|x| < 2^53 < 10^16).
      Store(p, d);
      return p + n + e;
    }
    if (n + e > 0) {
      // ddd.ddd: all digits, then the fraction's, from digit k on, again one
      // place to the right (a word shifted by whole bytes), then the point.
      const int k = n + e;  // the integer digits, 1 ≤ k ≤ 16
      Store(p, d);
      if (k <= 8) {
        Store(p + k + 1, d.middle >> (8 * (k - 1)));
        Store(p + 10, d.tail);
      } else {
        Store(p + k + 1, d.tail >> (8 * (k - 9)));
      }
      p[k] = '.';
      return p + n + 1;
    }
    // 0.000ddd: fixed is not longer than d.ddde-XX only with at most
    // 2 + (n > 1) zeros after the point.
    std::memcpy(p, "0.000000", 8);
    Store(p + 2 - e - n, d);
    return p + 2 - e;
  }
  p[0] = d.head;
  p[1] = '.';
  Store(p + 2, d.middle);
  Store(p + 10, d.tail);
  p += n + (n > 1);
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
