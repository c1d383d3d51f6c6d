// "Did you mean …?" for misspelt keys and enum values: the candidate at the
// smallest optimal-string-alignment distance (Levenshtein plus adjacent
// transpositions, so "omgea0" is one edit from "omega0"), compared without
// regard to case.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace usvtune {

// Edit distance between a and b, case-insensitive.
int EditDistance(std::string_view a, std::string_view b);

// The closest candidate, if it is near enough to be a plausible typo: at
// most max(1, |word| / 3) edits away (ties go to the earlier candidate).
// Failing that, the longest candidate of 2+ characters that starts
// `word`, so that a core field name with its unit suffix (`speed_m_s`,
// `hs_m`) finds the config key (`speed`, `hs`).
std::optional<std::string> ClosestMatch(std::string_view word,
                                        std::span<const std::string_view> candidates);

// `a, b, c` for a message listing the valid values.
std::string JoinNames(std::span<const std::string_view> names);

}  // namespace usvtune
