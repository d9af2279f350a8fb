// The bounds on sizes: a take that fits half the machine's memory passes, an absurd or
// overflowing count is an error that names what was asked, and NaN counts are refused.
#include "mocap/take/limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mocap {
namespace {

TEST(Limits, TheBudgetIsHalfOfSomeRealMemory) {
  const double budget = TakeMemoryBudgetBytes();
  EXPECT_GT(budget, 1e8);   // at least 100 MB on any machine that builds this
  EXPECT_LT(budget, 1e15);  // and not unbounded
}

TEST(Limits, TakeSizesAreCheckedBeforeTheyAreUsed) {
  EXPECT_TRUE(CheckTakeSize(72000, 50, "the take").ok());  // 10 min at 120 Hz, 50 markers
  const Status huge = CheckTakeSize(1e12, 50, "at 1e9 Hz the output");
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.message().find("at 1e9 Hz the output"), std::string::npos) << huge.message();
  EXPECT_FALSE(CheckTakeSize(1e300, 1e300, "x").ok());  // a product that overflows
  EXPECT_FALSE(CheckTakeSize(std::numeric_limits<double>::quiet_NaN(), 5, "x").ok());
  EXPECT_FALSE(CheckTakeSize(std::numeric_limits<double>::infinity(), 5, "x").ok());
}

}  // namespace
}  // namespace mocap
