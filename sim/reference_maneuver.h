#pragma once
// The reference commands of the paper's combined course and depth change (Section 3.A): depth from
// 200 ft to 600 ft while turning 120 deg to starboard, at 12 kn, for 1000 s. The paper does not
// give the shape of its references; here by default the depth and heading *rates* follow a
// raised-cosine bell over a window (zero rate and acceleration at both ends, no constant-rate
// plateau), because during a plateau, or once one plane has finished long before the other, a
// basis block is nearly constant and so nearly singular (with trapezoidal rates B.1 misclassifies
// jams the bell does not: the sensitivity table of docs/reproduction.md;
// docs/design-notes.md#reference-shapes). The pitch reference
// follows from the dive rate at constant speed U: theta_ref = -asin(zdot_ref / U) (nose down to
// dive), and its rate is differentiated analytically. Roll and roll rate references are zero.

#include "sim/measured_variables.h"

namespace subfdc::sim {

/// How the rate of a transition rises and falls over its window [start_s, end_s], T = end - start,
/// tau = (t - start) / T.
enum class RateShape {
  /// A raised-cosine bell: rate(t) = change / T * (1 - cos(2 pi tau)); zero rate and acceleration
  /// at both ends, peak 2 change / T at mid-window, no plateau. The default.
  kRaisedCosine,
  /// A trapezoid: the rate ramps linearly from 0 to h over the first ramp_fraction * T, holds h,
  /// and ramps back to 0 over the last ramp_fraction * T, h = change / (T (1 - ramp_fraction)).
  /// The acceleration jumps at the ramps' corners. The constant-rate plateau is the textbook
  /// depth-change and course-change command; here for comparison (docs/reproduction.md).
  kTrapezoid,
};

/// A transition of one quantity from `initial` to `initial + change` over [start_s, end_s].
struct RateTransition {
  double initial = 0.0;
  double change = 0.0;
  double start_s = 0.0;
  double end_s = 0.0;
  RateShape shape = RateShape::kRaisedCosine;
  double ramp_fraction = 0.25;  ///< Trapezoid only: each ramp's share of the window, (0, 0.5].

  double Value(double t_s) const;
  double Rate(double t_s) const;
  double Acceleration(double t_s) const;
  /// The largest |rate|: 2 |change| / T (raised cosine) or |change| / (T (1 - ramp_fraction)).
  double PeakRate() const;
  bool operator==(const RateTransition&) const = default;
};

/// The maneuver at constant speed. Invariants (Validate): speed > 0; each window has end > start
/// >= 0 and a ramp_fraction in (0, 0.5]; the peak dive rate stays below half the speed.
struct ReferenceManeuver {
  double speed_m_s = 0.0;
  RateTransition depth_m;      ///< NED depth, positive down.
  RateTransition heading_rad;  ///< Yaw; positive change turns to starboard.
  double duration_s = 0.0;

  /// Throws FieldError naming the field and the rule it breaks; its path is {"speed_m_s"},
  /// {"duration_s"}, {"depth_m"} or {"heading_rad"}.
  void Validate() const;
  /// Reference values of the eight measured variables at t_s.
  Measurement At(double t_s) const;
  bool operator==(const ReferenceManeuver&) const = default;
};

}  // namespace subfdc::sim
