// CLI11 validators shared by the subcommands, whose messages name the
// value given and the rule, in place of CLI11's stock ones (its
// NonNegativeNumber prints DBL_MAX as a 309-digit number and accepts nan).
// CLI11 prefixes the option: "--max-time: -1 must be a finite number of
// seconds >= 0".
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

#include "io/integer_limits.h"

namespace usvtune::cli {

// An empty path would read as "option not given" and be ignored.
inline CLI::Validator NonEmptyPath() {
  return CLI::Validator([](std::string& v) { return v.empty() ? std::string("empty path") : ""; },
                        "", "NonEmptyPath");
}

// A list option (--variants) given as "".
inline CLI::Validator NonEmptyList() {
  return CLI::Validator(
      [](std::string& v) { return v.empty() ? std::string("empty list") : std::string(); }, "",
      "NonEmptyList");
}

// Seconds: a finite decimal number >= 0.
inline CLI::Validator NonNegativeSeconds() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        double x = 0.0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (ec != std::errc() || end != v.data() + v.size() || !std::isfinite(x) || x < 0.0)
          return "\"" + v + "\" must be a finite number of seconds >= 0";
        return "";
      },
      "", "NonNegativeSeconds");
}

// A thread count: a whole number in [0, kMaxThreads] (the bound the
// configs' "threads" keys have too), parsed in 64 bits so that 4294967297
// is not read as 1.
inline CLI::Validator ThreadCount() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        std::int64_t n = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
        if (ec != std::errc() || end != v.data() + v.size() || n < 0 || n > kMaxThreads)
          return "\"" + v + "\" must be a whole number of threads in [0, " +
                 std::to_string(kMaxThreads) + "] (0: all cores)";
        return "";
      },
      "", "ThreadCount");
}

}  // namespace usvtune::cli
