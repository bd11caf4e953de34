#include "sim/reference_maneuver.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/environment.h"
#include "validation/field_error.h"

namespace subfdc::sim {

namespace {

void RequireWindow(const RateTransition& b, const char* name, const char* field) {
  if (!std::isfinite(b.initial) || !std::isfinite(b.change) || !std::isfinite(b.start_s) ||
      !std::isfinite(b.end_s)) {
    throw FieldError({field}, std::string(name) + ": every value must be finite");
  }
  if (!(b.start_s >= 0.0) || !(b.end_s > b.start_s)) {
    throw FieldError({field}, std::string(name) + ": window [" + std::to_string(b.start_s) + ", " +
                                  std::to_string(b.end_s) + "] s must have 0 <= start_s < end_s");
  }
  if (b.shape == RateShape::kTrapezoid && !(b.ramp_fraction > 0.0 && b.ramp_fraction <= 0.5)) {
    throw FieldError({field}, std::string(name) + ": ramp_fraction " +
                                  std::to_string(b.ramp_fraction) + " must lie in (0, 0.5]");
  }
}

}  // namespace

double RateTransition::Value(double t) const {
  if (t <= start_s) return initial;
  if (t >= end_s) return initial + change;
  const double T = end_s - start_s;
  const double tau = (t - start_s) / T;
  if (shape == RateShape::kRaisedCosine) {
    return initial + change * (tau - std::sin(2.0 * kPi * tau) / (2.0 * kPi));
  }
  // Trapezoid, in units of the window: rate h' = 1 / (1 - r), ramps of length r.
  const double r = ramp_fraction;
  const double h = 1.0 / (1.0 - r);
  double fraction;
  if (tau < r) {
    fraction = 0.5 * h * tau * tau / r;
  } else if (tau <= 1.0 - r) {
    fraction = 0.5 * h * r + h * (tau - r);
  } else {
    const double left = 1.0 - tau;
    fraction = 1.0 - 0.5 * h * left * left / r;
  }
  return initial + change * fraction;
}

double RateTransition::Rate(double t) const {
  if (t <= start_s || t >= end_s) return 0.0;
  const double T = end_s - start_s;
  const double tau = (t - start_s) / T;
  if (shape == RateShape::kRaisedCosine) return change / T * (1.0 - std::cos(2.0 * kPi * tau));
  const double r = ramp_fraction;
  const double h = change / (T * (1.0 - r));
  if (tau < r) return h * tau / r;
  if (tau <= 1.0 - r) return h;
  return h * (1.0 - tau) / r;
}

double RateTransition::Acceleration(double t) const {
  if (t <= start_s || t >= end_s) return 0.0;
  const double T = end_s - start_s;
  const double tau = (t - start_s) / T;
  if (shape == RateShape::kRaisedCosine) {
    return change / (T * T) * 2.0 * kPi * std::sin(2.0 * kPi * tau);
  }
  const double r = ramp_fraction;
  const double slope = change / (T * T * (1.0 - r) * r);
  if (tau < r) return slope;
  if (tau <= 1.0 - r) return 0.0;
  return -slope;
}

double RateTransition::PeakRate() const {
  const double T = end_s - start_s;
  if (shape == RateShape::kRaisedCosine) return 2.0 * std::abs(change) / T;
  return std::abs(change) / (T * (1.0 - ramp_fraction));
}

void ReferenceManeuver::Validate() const {
  if (!(speed_m_s > 0.0) || !std::isfinite(speed_m_s)) {
    throw FieldError({"speed_m_s"}, "maneuver speed is " + std::to_string(speed_m_s) +
                                        " m/s: it must be finite and positive");
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw FieldError({"duration_s"}, "maneuver duration is " + std::to_string(duration_s) +
                                         " s: it must be finite and positive");
  }
  RequireWindow(depth_m, "depth reference", "depth_m");
  RequireWindow(heading_rad, "heading reference", "heading_rad");
  const double peak_dive_rate = depth_m.PeakRate();
  if (!(peak_dive_rate < 0.5 * speed_m_s)) {
    throw FieldError({"depth_m"}, "depth reference: peak dive rate " +
                                      std::to_string(peak_dive_rate) +
                                      " m/s must stay below half the speed (" +
                                      std::to_string(0.5 * speed_m_s) + " m/s, a 30 deg pitch)");
  }
}

Measurement ReferenceManeuver::At(double t) const {
  const double dive_rate = depth_m.Rate(t);
  const double dive_accel = depth_m.Acceleration(t);
  const double sine = dive_rate / speed_m_s;
  Measurement ref = Measurement::Zero();
  ref(Index(MeasuredVariable::kDepth)) = depth_m.Value(t);
  ref(Index(MeasuredVariable::kPitch)) = -std::asin(sine);
  ref(Index(MeasuredVariable::kDepthRate)) = dive_rate;
  ref(Index(MeasuredVariable::kPitchRate)) =
      -(dive_accel / speed_m_s) / std::sqrt(1.0 - sine * sine);
  ref(Index(MeasuredVariable::kYaw)) = heading_rad.Value(t);
  ref(Index(MeasuredVariable::kYawRate)) = heading_rad.Rate(t);
  return ref;
}

}  // namespace subfdc::sim
