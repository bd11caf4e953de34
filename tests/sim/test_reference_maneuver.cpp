// The reference transitions: each shape's value, rate and acceleration are consistent (the rate is
// the value's derivative, the acceleration the rate's), reach the change exactly, and peak where
// their closed forms say.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/reference_maneuver.h"

namespace subfdc::sim {
namespace {

RateTransition Transition(RateShape shape) {
  RateTransition t;
  t.initial = 61.0;
  t.change = 122.0;
  t.start_s = 10.0;
  t.end_s = 560.0;
  t.shape = shape;
  t.ramp_fraction = 0.2;
  return t;
}

class RateTransitionTest : public ::testing::TestWithParam<RateShape> {};

TEST_P(RateTransitionTest, RateAndAccelerationAreTheDerivatives) {
  const RateTransition t = Transition(GetParam());
  constexpr double h = 1e-4;
  for (double s = 11.0; s < 559.0; s += 3.7) {
    const double rate = (t.Value(s + h) - t.Value(s - h)) / (2.0 * h);
    EXPECT_NEAR(t.Rate(s), rate, 1e-8 * t.PeakRate()) << "at " << s;
    // Away from the trapezoid's corners (where the acceleration jumps).
    const double tau = (s - t.start_s) / (t.end_s - t.start_s);
    if (std::abs(tau - 0.2) < 1e-3 || std::abs(tau - 0.8) < 1e-3) continue;
    const double acceleration = (t.Rate(s + h) - t.Rate(s - h)) / (2.0 * h);
    EXPECT_NEAR(t.Acceleration(s), acceleration, 1e-6 * t.PeakRate()) << "at " << s;
  }
}

TEST_P(RateTransitionTest, StartsAndEndsAtRestAtTheGivenValues) {
  const RateTransition t = Transition(GetParam());
  EXPECT_EQ(t.Value(0.0), 61.0);
  EXPECT_EQ(t.Value(10.0), 61.0);
  EXPECT_EQ(t.Value(560.0), 183.0);
  EXPECT_EQ(t.Value(900.0), 183.0);
  EXPECT_NEAR(t.Value(559.999999), 183.0, 1e-6);
  EXPECT_EQ(t.Rate(5.0), 0.0);
  EXPECT_EQ(t.Rate(600.0), 0.0);
  EXPECT_NEAR(t.Value(285.0), 122.0, 1e-12);  // symmetric: half the change at mid-window
}

TEST_P(RateTransitionTest, PeakRateIsTheLargestRate) {
  const RateTransition t = Transition(GetParam());
  double largest = 0.0;
  for (double s = 10.0; s <= 560.0; s += 0.05) largest = std::max(largest, std::abs(t.Rate(s)));
  EXPECT_NEAR(largest, t.PeakRate(), 1e-9 * t.PeakRate());
  const double window = 550.0;
  EXPECT_DOUBLE_EQ(t.PeakRate(), GetParam() == RateShape::kRaisedCosine
                                     ? 2.0 * 122.0 / window
                                     : 122.0 / (window * (1.0 - 0.2)));
}

INSTANTIATE_TEST_SUITE_P(Shapes, RateTransitionTest,
                         ::testing::Values(RateShape::kRaisedCosine, RateShape::kTrapezoid));

TEST(RateTransition, TrapezoidHoldsItsPlateau) {
  const RateTransition t = Transition(RateShape::kTrapezoid);
  const double plateau = t.PeakRate();
  for (double s = 10.0 + 0.2 * 550.0; s <= 560.0 - 0.2 * 550.0; s += 10.0) {
    EXPECT_DOUBLE_EQ(t.Rate(s), plateau);
    EXPECT_EQ(t.Acceleration(s), 0.0);
  }
}

TEST(ReferenceManeuver, ABadRampIsAnError) {
  ReferenceManeuver m;
  m.speed_m_s = 6.0;
  m.duration_s = 1000.0;
  m.depth_m = Transition(RateShape::kTrapezoid);
  m.heading_rad = Transition(RateShape::kRaisedCosine);
  m.heading_rad.change = 2.0;
  EXPECT_NO_THROW(m.Validate());
  m.depth_m.ramp_fraction = 0.6;
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  m.depth_m.ramp_fraction = 0.0;
  EXPECT_THROW(m.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::sim
