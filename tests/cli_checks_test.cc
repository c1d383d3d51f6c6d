// The shared CLI11 validators: each accepts what its rule allows and
// names the value it rejects, in a message of one short line.
#include "apps/cli_checks.h"

#include <gtest/gtest.h>

#include <string>

namespace usvtune::cli {
namespace {

// The validator's message for `value` ("" when accepted).
std::string Check(const CLI::Validator& v, std::string value) { return v(value); }

TEST(CliChecks, ThreadCountIsRangeCheckedIn64Bits) {
  const CLI::Validator v = ThreadCount();
  for (const char* ok : {"0", "1", "8", "1024"}) EXPECT_EQ(Check(v, ok), "") << ok;
  // 4294967297 = 2^32 + 1 would read as 1 through a 32-bit cast.
  for (const char* bad :
       {"4294967297", "4294967296", "99999999999999999999", "1025", "-1", "abc", "2.5", "", "8 "}) {
    const std::string msg = Check(v, bad);
    EXPECT_NE(msg, "") << bad;
    EXPECT_NE(msg.find(std::string("\"") + bad + "\""), std::string::npos) << msg;
    EXPECT_LT(msg.size(), 100u) << msg;
  }
}

TEST(CliChecks, SecondsMustBeFiniteAndNonNegative) {
  const CLI::Validator v = NonNegativeSeconds();
  for (const char* ok : {"0", "1.5", "3600", "1e3"}) EXPECT_EQ(Check(v, ok), "") << ok;
  for (const char* bad : {"-1", "nan", "inf", "-0.5", "abc", "1s", ""}) {
    const std::string msg = Check(v, bad);
    EXPECT_NE(msg.find("must be a finite number of seconds >= 0"), std::string::npos) << bad;
    EXPECT_LT(msg.size(), 100u) << msg;
  }
}

TEST(CliChecks, EmptyPathsAndListsAreRejected) {
  EXPECT_EQ(Check(NonEmptyPath(), ""), "empty path");
  EXPECT_EQ(Check(NonEmptyPath(), "a.json"), "");
  EXPECT_EQ(Check(NonEmptyList(), ""), "empty list");
  EXPECT_EQ(Check(NonEmptyList(), "LESO"), "");
}

}  // namespace
}  // namespace usvtune::cli
