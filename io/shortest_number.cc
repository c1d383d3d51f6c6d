// The shortest round-trip decimal of a double, laid out byte for byte as
// std::to_chars(first, last, x) lays it out ([charconv.to.chars] p2: the
// shortest digits, the closest of them to x, in fixed or scientific form,
// whichever is shorter, fixed on a tie).
//
// The digits come from Dragonbox (Jeon 2020, in libfmt as
// fmt::detail::dragonbox::to_decimal): the same specification as the Ryu
// that libstdc++ runs (the shortest significand s and exponent e with
// s·10^e inside x's rounding interval, the closest to x, ties to even s).
// The whole conversion is ≈ 2× faster than libstdc++'s to_chars on the
// bench logs' numbers (benchmarks/RESULTS.md "h3-logfmt", "h5-digits"),
// three quarters of it Dragonbox, the rest our digits (split in SSE2 lanes
// on x86-64) and our layout. Both are tested against std::to_chars on
// random bit patterns and on the awkward cases
// (tests/shortest_number_test.cc).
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

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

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

// The number of decimal digits n of 1 ≤ s < 10^17 and the multiplier
// 10^(17−n) that puts its first digit at the top of 17, from the bit length
// b of s: t = floor(log10(2)·b) (1233/4096 ≈ log10 2) is n or n − 1, and
// s ≥ 10^t tells which. One table row per b holds both outcomes, so that n
// and the multiplier are one load and one comparison away from s (the
// multiply by 1233 and the second lookup cost 1.04×, RESULTS.md
// "h5-digits").
struct DigitCountEntry {
  std::uint64_t threshold;         // 10^t: n = t + (s ≥ 10^t)
  std::uint64_t multiplier_below;  // 10^(17−t), for n = t
  std::uint64_t multiplier_above;  // 10^(16−t), for n = t + 1
  int count_below;                 // t
};

constexpr auto kDigitCounts = [] {
  std::array<DigitCountEntry, 58> table{};  // b ≤ 57, as s < 10^17 < 2^57
  for (int b = 1; b < 58; ++b) {
    const int t = (b * 1233) >> 12;
    // t = 17 only for b = 57, where s < 10^17 = 10^t: no multiplier above.
    table[b] = {kPow10[t], kPow10[17 - t], kPow10[t < 17 ? 16 - t : 0], t};
  }
  return table;
}();

struct LeftAligned {
  int n;            // the digits of s
  std::uint64_t t;  // s·10^(17−n) < 10^17
};

LeftAligned AlignLeft(std::uint64_t s) {
  const DigitCountEntry& c = kDigitCounts[64 - __builtin_clzll(s)];  // s ≥ 1
  const bool above = s >= c.threshold;
  return {c.count_below + above, s * (above ? c.multiplier_above : c.multiplier_below)};
}

// Every digit split below is a multiply-shift: for a divisor d and
// m = ⌈2^k/d⌉, ⌊v·m/2^k⌋ = ⌊v/d⌋ for every 0 ≤ v < 2^k/(m·d − 2^k), because
// v·m/2^k = v/d + v·(m·d − 2^k)/(d·2^k) exceeds v/d by less than 1/d, and
// v/d is at least 1/d below the next integer.

constexpr std::uint64_t kTen8 = 100000000;

void Store(char* out, std::uint64_t word) { std::memcpy(out, &word, sizeof word); }

#if defined(__SSE2__) && defined(__x86_64__)

// The 16 digits of hi·10^8 + lo (hi, lo < 10^8, in the 64-bit lanes of v)
// as ASCII bytes in one xmm, the first in the lowest byte, leading zeros
// included. The splits run in the vector units (pmuludq, pmulhuw, pmullw:
// the x86-64 baseline) instead of ten scalar multiplies beside Dragonbox's
// (RESULTS.md "h5-digits"). The three splits, each exact in its range by
// the rule above:
//   ÷10^4 in 64-bit lanes: m = 3518437209, k = 45, exact for v < 3.0·10^10
//     (v < 10^8; v·m < 3.6·10^17 fits the 64-bit product);
//   ÷100 in 16-bit lanes: m = 5243, k = 16 + 3 (the high half, then >> 3),
//     exact for v < 43690 (v < 10^4);
//   ÷10 in 16-bit lanes: m = 6554, k = 16 (the high half), exact for
//     v < 16384 (v < 100).
// Each remainder is v − d·⌊v/d⌋ in lanes wide enough for v.
__m128i SixteenDigitsOf(__m128i v) {  // 64-bit lanes {hi, lo}
  const __m128i q4 = _mm_srli_epi64(_mm_mul_epu32(v, _mm_set1_epi64x(3518437209)), 45);
  const __m128i r4 = _mm_sub_epi64(v, _mm_mul_epu32(q4, _mm_set1_epi64x(10000)));
  // 32-bit lanes {abcd, efgh, ijkl, mnop}, each < 10^4 (its upper 16 bits 0).
  const __m128i quads = _mm_or_si128(q4, _mm_slli_epi64(r4, 32));
  const __m128i q2 = _mm_srli_epi16(_mm_mulhi_epu16(quads, _mm_set1_epi32(5243)), 3);
  const __m128i r2 = _mm_sub_epi16(quads, _mm_mullo_epi16(q2, _mm_set1_epi32(100)));
  // 16-bit lanes {ab, cd, ef, ..., op}, each < 100 (the zero upper 16 bits
  // of each 32-bit lane gave 0 quotients there; r2 shifted fills them).
  const __m128i pairs = _mm_or_si128(q2, _mm_slli_epi32(r2, 16));
  const __m128i tens = _mm_mulhi_epu16(pairs, _mm_set1_epi16(6554));
  // (pairs << 8) − tens·(10·256 − 1) = ((pairs − 10·tens) << 8) + tens: the
  // units in the high byte and the tens in the low one, no lane borrowing
  // (the result is < 2^16, so the wrap of pmullw is exact).
  const __m128i digits =
      _mm_sub_epi16(_mm_slli_epi16(pairs, 8), _mm_mullo_epi16(tens, _mm_set1_epi16(2559)));
  return _mm_or_si128(digits, _mm_set1_epi8('0'));
}

// The 17 digits of t < 10^17, leading zeros included: the first one and the
// other 16 in an xmm (`rest`), the same work for every t.
struct SeventeenDigits {
  char head;
  __m128i rest;  // digits 1–16, digit 1 in the lowest byte
};

SeventeenDigits DigitsOf(std::uint64_t t) {
  // One scalar split (digits 0–8 and 9–16), the head in the vector too.
  const std::uint64_t top = t / kTen8;  // < 10^9 < 2^30
  const __m128i v =
      _mm_set_epi64x(static_cast<std::int64_t>(t - top * kTen8), static_cast<std::int64_t>(top));
  // ÷10^8 of lane 0: m = 1441151881, k = 57, exact for v < 5.9·10^9
  // (v·m < 1.5·10^18 fits); lane 1 is multiplied by 0 and keeps lo.
  const __m128i head = _mm_srli_epi64(_mm_mul_epu32(v, _mm_set_epi64x(0, 1441151881)), 57);
  const __m128i hi_lo = _mm_sub_epi64(v, _mm_mul_epu32(head, _mm_set1_epi64x(100000000)));
  return {static_cast<char>('0' + _mm_cvtsi128_si32(head)), SixteenDigitsOf(hi_lo)};
}

// Digits 1–8 and 9–16 as words (the layout shifts them by whole bytes).
std::uint64_t Middle(const SeventeenDigits& d) {
  return static_cast<std::uint64_t>(_mm_cvtsi128_si64(d.rest));
}
std::uint64_t Tail(const SeventeenDigits& d) {
  return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(d.rest, d.rest)));
}

// Digits 1–16 at out.
void StoreRest(char* out, const SeventeenDigits& d) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), d.rest);
}

#else  // not x86-64: the same digits with scalar multiplies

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

// The 17 digits of t < 10^17, leading zeros included: the first one and two
// words of eight (`middle`, `tail`), the same work for every t.
struct SeventeenDigits {
  char head;
  std::uint64_t middle;  // digits 1–8
  std::uint64_t tail;    // digits 9–16
};

SeventeenDigits DigitsOf(std::uint64_t t) {
  constexpr std::uint64_t kTen16 = 10000000000000000ull;
  const std::uint64_t head = t / kTen16;
  const std::uint64_t rest = t - head * kTen16;
  return {static_cast<char>('0' + head), EightDigits(static_cast<std::uint32_t>(rest / kTen8)),
          EightDigits(static_cast<std::uint32_t>(rest % kTen8))};
}

std::uint64_t Middle(const SeventeenDigits& d) { return d.middle; }
std::uint64_t Tail(const SeventeenDigits& d) { return d.tail; }

void StoreRest(char* out, const SeventeenDigits& d) {
  Store(out, d.middle);
  Store(out + 8, d.tail);
}

#endif

void Store(char* out, const SeventeenDigits& d) {
  out[0] = d.head;
  StoreRest(out + 1, d);
}

// The rare cases, out of the way of the common one (one branch there).
[[gnu::noinline]] char* WriteSpecialNumber(char* first, double x) {
  if (std::isnan(x)) {
    std::memcpy(first, "nan", 3);
    return first + 3;
  }
  if (x == 0) {
    char* p = first;
    if (std::signbit(x)) *p++ = '-';
    *p = '0';
    return p + 1;
  }
  return std::to_chars(first, first + kShortestNumberChars, x).ptr;
}

}  // namespace

char* WriteShortestNumber(char* first, double x) {
  // ±0, NaN, ±inf, and |x| ≥ 2^53, where the fixed form of a large integer
  // may need digits beyond the shortest ones (left to to_chars, none in the
  // logs), in one test of the bits: the magnitude's bit patterns are ordered
  // as the magnitudes are (NaN above inf), and 0 − 1 wraps to the top.
  // Below 2^53 the spacing of doubles is at most 1, so the only integer in
  // x's rounding interval is x itself: an s·10^e with e ≥ 0 is x exactly,
  // and its fixed form is s followed by e zeros.
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t magnitude = bits & ~(std::uint64_t{1} << 63);
  constexpr std::uint64_t kTwo53Bits = 0x4340000000000000ull;  // 2^53
  if (magnitude - 1 >= kTwo53Bits - 1) return WriteSpecialNumber(first, x);
  // The sign is always stored and kept only for x < 0: for x > 0 every form
  // below writes its first character over it.
  *first = '-';
  char* p = first + (bits >> 63);
  const auto dec = fmt::detail::dragonbox::to_decimal(x);
  const std::uint64_t s = dec.significand;  // < 10^17: at most 17 digits
  const int e = dec.exponent;               // |x| ≈ s·10^e, s without trailing zeros
  const LeftAligned aligned = AlignLeft(s);
  const int n = aligned.n;
  // s's digits first, then zeros: s·10^(17−n) written with 17 digits. Every
  // form below stores these fixed-size words at fixed offsets (the bytes
  // past the text are overwritten by what follows: kShortestNumberRoom).
  const SeventeenDigits d = DigitsOf(aligned.t);
  // The fixed form ddd000, ddd.ddd or 0.000ddd wherever it is not longer
  // than the scientific d[.ddd]e±XX (n + (n > 1) + 4 characters, a third
  // exponent digit only below 1e-99), decided per case, the common ones
  // first: ddd.ddd (n + 1 characters) always wins, as does 0.000ddd
  // (2 − e = n + 2 − k) with −k ≤ 2 + (n > 1) zeros after the point, and
  // ddd000 (n + e) with e ≤ 4 + (n > 1) zeros.
  const int k = n + e;  // the integer digits of the fixed form (≤ 0: none)
  if (k > 0 && e < 0) {
    // ddd.ddd: all digits, then the fraction's, from digit k on, again one
    // place to the right (a word shifted by whole bytes), then the point.
    // 1 ≤ k ≤ 16 (|x| < 2^53 < 10^16).
    Store(p, d);
    if (k <= 8) {
      Store(p + k + 1, Middle(d) >> (8 * (k - 1)));
      Store(p + 10, Tail(d));
    } else {
      Store(p + k + 1, Tail(d) >> (8 * (k - 9)));
    }
    p[k] = '.';
    return p + n + 1;
  }
  if (k <= 0 && -k <= 2 + (n > 1)) {
    // 0.000ddd: "0.000000" and the digits over it.
    std::memcpy(p, "0.000000", 8);
    Store(p + 2 - k, d);
    return p + 2 - e;
  }
  if (e >= 0 && e <= 4 + (n > 1)) {
    // s and e zeros: d has 17 − n ≥ e + 1 of them, as n + e ≤ 16
    // (|x| < 2^53 < 10^16).
    Store(p, d);
    return p + k;
  }
  const int exp10 = k - 1;  // the scientific exponent
  p[0] = d.head;
  p[1] = '.';
  StoreRest(p + 2, d);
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
