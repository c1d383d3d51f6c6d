// Doubles in the CSV outputs (the run log, the bench logs and tables): the
// shortest decimal that reads back to the same double (std::to_chars
// without a precision, C++17 [charconv.to.chars]), with no locale and no
// allocation. A per-step log is mostly short numbers (t = 0.05, an exact 0,
// a saturated τ = 20): %.17g spent 17 digits on each and is what made the
// logs large and slow (issue 12 point 5).
#pragma once

#include <cstddef>

namespace usvtune {

// The longest output: sign, 17 digits, the point and "e-308" (to_chars
// picks the fixed form only when it is not longer than the scientific one).
inline constexpr std::size_t kShortestNumberChars = 24;

// The room WriteShortestNumber needs from `first`: it stores its digits as
// whole 8- and 16-byte words at fixed offsets (shortest_number.cc), so it
// may write scratch bytes past the end it returns, up to first + 26.
inline constexpr std::size_t kShortestNumberRoom = 32;

// Writes x at `first` and returns one past its last character; needs
// kShortestNumberRoom of room (the bytes past the returned end are not
// kept: the next number or separator overwrites them). The bytes are those of std::to_chars(first,
// last, x), except that NaN is always "nan" (to_chars would keep a sign
// bit, which no reader needs); ±inf is "inf"/"-inf", -0 is "-0". Faster
// than libstdc++'s to_chars (shortest_number.cc), which is what the bench's
// 11.5 M logged numbers cost (issue 12 point 5).
char* WriteShortestNumber(char* first, double x);

}  // namespace usvtune
