#include "sim/reference_maneuver.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/environment.h"

namespace subfdc::sim {

namespace {

void RequireWindow(const BellTransition& b, const char* name) {
  if (!std::isfinite(b.initial) || !std::isfinite(b.change) || !std::isfinite(b.start_s) ||
      !std::isfinite(b.end_s)) {
    throw std::invalid_argument(std::string(name) + ": every value must be finite");
  }
  if (!(b.start_s >= 0.0) || !(b.end_s > b.start_s)) {
    throw std::invalid_argument(std::string(name) + ": window [" + std::to_string(b.start_s) +
                                ", " + std::to_string(b.end_s) +
                                "] s must have 0 <= start_s < end_s");
  }
}

}  // namespace

double BellTransition::Value(double t) const {
  if (t <= start_s) return initial;
  if (t >= end_s) return initial + change;
  const double T = end_s - start_s;
  const double tau = (t - start_s) / T;
  return initial + change * (tau - std::sin(2.0 * kPi * tau) / (2.0 * kPi));
}

double BellTransition::Rate(double t) const {
  if (t <= start_s || t >= end_s) return 0.0;
  const double T = end_s - start_s;
  const double tau = (t - start_s) / T;
  return change / T * (1.0 - std::cos(2.0 * kPi * tau));
}

double BellTransition::Acceleration(double t) const {
  if (t <= start_s || t >= end_s) return 0.0;
  const double T = end_s - start_s;
  const double tau = (t - start_s) / T;
  return change / (T * T) * 2.0 * kPi * std::sin(2.0 * kPi * tau);
}

void ReferenceManeuver::Validate() const {
  if (!(speed_m_s > 0.0) || !std::isfinite(speed_m_s)) {
    throw std::invalid_argument("maneuver speed is " + std::to_string(speed_m_s) +
                                " m/s: it must be finite and positive");
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("maneuver duration is " + std::to_string(duration_s) +
                                " s: it must be finite and positive");
  }
  RequireWindow(depth_m, "depth reference");
  RequireWindow(heading_rad, "heading reference");
  const double peak_dive_rate = 2.0 * std::abs(depth_m.change) / (depth_m.end_s - depth_m.start_s);
  if (!(peak_dive_rate < 0.5 * speed_m_s)) {
    throw std::invalid_argument("depth reference: peak dive rate " +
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
