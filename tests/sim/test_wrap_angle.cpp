// WrapAngle against std::remainder(a, 2 pi), which it must equal bit for bit, fast path or not.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rng/xoshiro256.h"
#include "sim/wrap_angle.h"

namespace subfdc::sim {
namespace {

std::uint64_t Bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

TEST(WrapAngle, EqualsTheLibraryRemainderBitForBit) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> angles = {0.0,
                                -0.0,
                                kPi,
                                -kPi,
                                std::nextafter(kPi, inf),
                                std::nextafter(kPi, 0.0),
                                std::nextafter(-kPi, -inf),
                                std::nextafter(-kPi, 0.0),
                                2.0 * kPi,
                                -2.0 * kPi,
                                3.0 * kPi,
                                -3.0 * kPi,
                                5.0 * kPi,
                                std::numeric_limits<double>::denorm_min(),
                                1e300,
                                -1e300};
  rng::Xoshiro256StarStar stream(20261221);
  for (int i = 0; i < 20000; ++i) angles.push_back(40.0 * stream.NextUniform() - 20.0);
  for (int i = 0; i < 2000; ++i) angles.push_back(2.0 * kPi * stream.NextUniform() - kPi);
  for (const double a : angles) {
    SCOPED_TRACE(a);
    EXPECT_EQ(Bits(WrapAngle(a)), Bits(std::remainder(a, 2.0 * kPi)));
  }
}

TEST(WrapAngle, WrapsToTheNearestTurnAndMakesNonFiniteAnglesNaN) {
  EXPECT_NEAR(WrapAngle(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(7.0), 7.0 - 2.0 * kPi, 1e-15);
  EXPECT_TRUE(std::signbit(WrapAngle(-0.0)));
  EXPECT_TRUE(std::isnan(WrapAngle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(WrapAngle(std::numeric_limits<double>::infinity())));
}

}  // namespace
}  // namespace subfdc::sim
