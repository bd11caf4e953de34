#include <gtest/gtest.h>

#include <cmath>

#include "render/ticks.h"

namespace subfdc::render {
namespace {

TEST(NiceStep, IsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(NiceStep(10.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(NiceStep(10.0, 3), 5.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.37, 4), 0.1);
  EXPECT_DOUBLE_EQ(NiceStep(4400.0, 5), 1000.0);
  EXPECT_DOUBLE_EQ(NiceStep(1.0, 1), 1.0);  // exact powers are kept, not bumped to 2
  for (double span : {0.013, 0.7, 3.3, 91.0, 12345.0}) {
    const double step = NiceStep(span, 6);
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << span << " -> " << step;
    EXPECT_GE(step * 6, span * (1 - 1e-9));
  }
}

TEST(NiceAxis, TicksAreMultiplesOfTheStepInsideTheRange) {
  const AxisTicks a = NiceAxis(-3.2, 41.7, 5, 0.05);
  EXPECT_LT(a.lo, -3.2);
  EXPECT_GT(a.hi, 41.7);
  EXPECT_DOUBLE_EQ(a.step, 10.0);
  ASSERT_EQ(a.ticks.size(), 5u);
  EXPECT_DOUBLE_EQ(a.ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(a.ticks.back(), 40.0);
}

TEST(NiceAxis, SnapRoundsTheRangeOutToTicks) {
  const AxisTicks a = NiceAxis(123.0, 987.0, 5, 0.0, true);
  EXPECT_DOUBLE_EQ(a.step, 200.0);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 1000.0);
  EXPECT_EQ(a.ticks.size(), 6u);
}

TEST(NiceAxis, DegenerateRangeIsWidened) {
  const AxisTicks a = NiceAxis(5.0, 5.0, 4, 0.0);
  EXPECT_LT(a.lo, 5.0);
  EXPECT_GT(a.hi, 5.0);
  EXPECT_GE(a.ticks.size(), 2u);
}

TEST(FormatTick, DecimalsFollowTheStepAndMinusIsTypographic) {
  EXPECT_EQ(FormatTick(250.0, 50.0), "250");
  EXPECT_EQ(FormatTick(0.5, 0.5), "0.5");
  EXPECT_EQ(FormatTick(-0.25, 0.05), "\u22120.25");
  EXPECT_EQ(FormatTick(-0.0, 1.0), "0");
  EXPECT_EQ(FormatTick(1e-17, 0.1), "0.0");  // round-off from tick arithmetic is not "1e-17"
}

}  // namespace
}  // namespace subfdc::render
