// The scenario's own checks (core/sim/scenario.h): the one rule that a time
// base increases strictly, as the config reader and Scenario::IsValid use it.
#include "core/sim/scenario.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace usvtune {
namespace {

TEST(FirstNonIncreasing, StrictlyIncreasingHasNone) {
  EXPECT_FALSE(FirstNonIncreasing(std::vector<double>{}));
  EXPECT_FALSE(FirstNonIncreasing(std::vector<double>{3.0}));
  EXPECT_FALSE(FirstNonIncreasing(std::vector<double>{-1.0, 0.0, 1e-12, 5.0}));
}

TEST(FirstNonIncreasing, NamesTheFirstSampleNotAfterItsPredecessor) {
  // Every prefix ending before the answer increases; the answer itself
  // does not exceed its predecessor.
  const std::vector<std::vector<double>> cases = {
      {0.0, 0.1, 0.1, 0.3}, {0.0, 0.2, 0.1, 0.0}, {1.0, 0.0}, {0.0, 1.0, 2.0, 2.0, 1.0}};
  for (const std::vector<double>& t : cases) {
    const std::optional<std::size_t> i = FirstNonIncreasing(t);
    ASSERT_TRUE(i);
    ASSERT_GE(*i, 1u);
    EXPECT_FALSE(t[*i] > t[*i - 1]);
    EXPECT_FALSE(FirstNonIncreasing(std::span<const double>(t.data(), *i)));
  }
}

TEST(FirstNonIncreasing, NanIsNotAnIncrease) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(FirstNonIncreasing(std::vector<double>{0.0, nan, 2.0}), 1u);
}

TEST(ScenarioIsValid, InputScheduleRowIsTheFirstNonIncreasingTime) {
  Scenario s;
  s.controller.type = ControllerOptions::Type::kOpenLoop;
  InputSchedule schedule;
  schedule.t = {0.0, 1.0, 2.0, 1.5, 3.0};
  schedule.tau_b.assign(schedule.t.size(), Eigen::Vector3d::Zero());
  s.controller.open_loop.schedule = schedule;
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  // Rows count from 1, as in the csv's data.
  const std::size_t row = *FirstNonIncreasing(schedule.t) + 1;
  EXPECT_NE(why.find("controller.input_csv"), std::string::npos) << why;
  EXPECT_NE(why.find("(row " + std::to_string(row) + ")"), std::string::npos) << why;

  schedule.t = {0.0, 1.0, 2.0, 2.5, 3.0};
  s.controller.open_loop.schedule = schedule;
  EXPECT_TRUE(s.IsValid(&why)) << why;
}

}  // namespace
}  // namespace usvtune
