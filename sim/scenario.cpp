#include "sim/scenario.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "validation/field_error.h"

namespace subfdc::sim {

namespace {

[[noreturn]] void Reject(const FieldPath& field, double value, const std::string& rule) {
  throw FieldError(field, field.Text() + " = " + std::to_string(value) + ": " + rule);
}

void RequireFinite(const FieldPath& field, double value) {
  if (!std::isfinite(value)) Reject(field, value, "must be a finite number");
}

void RequireRange(const FieldPath& field, double value, double lo, double hi) {
  RequireFinite(field, value);
  if (value < lo || value > hi) {
    Reject(field, value, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

std::size_t Scenario::SampleCount() const {
  return static_cast<std::size_t>(std::floor(maneuver.duration_s / sample_time_s + 1e-9)) + 1;
}

BuoyancyErrorModel Scenario::BuoyancyError() const {
  return {maneuver.depth_m.initial, buoyancy_k1_per_m, buoyancy_k2_per_m2, buoyancy_k3_per_m3};
}

void Scenario::Validate() const {
  RequireRange({"vehicle", "length_m"}, vehicle_length_m, kMinLengthM, kMaxLengthM);
  static const char* kSurfaceNames[] = {"rudder", "stern_plane", "bow_plane"};
  for (int s = 0; s < kSurfaceCount; ++s) {
    RequireRange({"vehicle", "limits", kSurfaceNames[s]}, surface_limits.max_deflection_rad[s],
                 1e-3, kPi / 2.0);
  }
  RequireRange({"vehicle", "actuator", "time_constant_s"}, actuator_dynamics.time_constant_s, 0.0,
               10.0);
  RequireRange({"vehicle", "actuator", "rate_limit_rad_s"}, actuator_dynamics.rate_limit_rad_s, 0.0,
               100.0);
  RequireRange({"vehicle", "buoyancy", "k1_per_m"}, buoyancy_k1_per_m, -1e-2, 1e-2);
  RequireRange({"vehicle", "buoyancy", "k2_per_m2"}, buoyancy_k2_per_m2, -1e-4, 1e-4);
  RequireRange({"vehicle", "buoyancy", "k3_per_m3"}, buoyancy_k3_per_m3, -1e-6, 1e-6);
  RequireRange({"maneuver", "duration_s"}, maneuver.duration_s, sample_time_s, kMaxDurationS);
  RequireRange({"maneuver", "depth", "initial_m"}, maneuver.depth_m.initial, 0.0, 1000.0);
  RequireRange({"maneuver", "depth", "final_m"}, maneuver.depth_m.initial + maneuver.depth_m.change,
               0.0, 1000.0);
  ValidateWithin({"maneuver"}, [&] { maneuver.Validate(); });
  ValidateWithin({"autopilot"}, [&] { autopilot.Validate(); });
  RequireRange({"sample_time_s"}, sample_time_s, kMinSampleTimeS, kMaxSampleTimeS);
  if (faults.size() > kMaxFaults) {
    Reject({"faults"}, static_cast<double>(faults.size()),
           "at most " + std::to_string(kMaxFaults) + " faults");
  }
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const auto& f = faults[i];
    const FieldPath at{"faults", i};
    RequireRange(at / FieldPath{"time_s"}, f.time_s, 0.0, maneuver.duration_s);
    if (f.angle_rad) {
      const double limit = surface_limits.max_deflection_rad[Index(JammedSurface(f.kind))];
      RequireRange(at / FieldPath{"angle_rad"}, *f.angle_rad, -limit, limit);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (JammedSurface(faults[j].kind) == JammedSurface(f.kind)) {
        Reject(at / FieldPath{"kind"}, static_cast<double>(i), "the same surface is jammed twice");
      }
    }
  }
  // MeasurementNoise checks amplitudes and repeats; construct one to apply those rules here.
  ValidateWithin({"noise"}, [&] { MeasurementNoise(noise, noise_seed); });
  ValidateWithin({"model_mismatch"}, [&] { model_mismatch.Validate(); });
  RequireRange({"recovery", "delay_s"}, recovery.delay_s, 0.0, kMaxDurationS);
  if (recovery.speed_after_m_s) {
    RequireRange({"recovery", "speed_after_m_s"}, *recovery.speed_after_m_s, kMinRecoverySpeedMS,
                 kMaxRecoverySpeedMS);
  }
  RequireFinite({"recovery", "ramp_m_s2"}, recovery.ramp_m_s2);
  if (!(recovery.ramp_m_s2 > 0.0) || recovery.ramp_m_s2 > kMaxRecoveryRampMS2) {
    Reject({"recovery", "ramp_m_s2"}, recovery.ramp_m_s2,
           "must lie in (0, " + std::to_string(kMaxRecoveryRampMS2) + "]");
  }
}

OdeIntegrator::Options DefaultIntegratorOptions() {
  OdeIntegrator::Options options;
  // One Bogacki-Shampine step per sample: what the adaptive 3(2) pair of the same formula took
  // almost always at relative tolerance 1e-7, for 3 rhs calls instead of 4 and none of ARKODE's
  // bookkeeping (docs/performance.md compares the two; the tolerances below serve the adaptive
  // methods when a request picks one).
  options.method = OdeIntegrator::Method::kFixedStepRk3;
  options.relative_tolerance = 1e-7;
  Eigen::VectorXd atol(kConstantSpeedStateSize);
  // v w p q r | x y z phi theta psi | surfaces
  atol << 1e-8, 1e-8, 1e-10, 1e-10, 1e-10, 1e-6, 1e-6, 1e-6, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9;
  options.absolute_tolerances = atol;
  // The paper's sample time: the fixed step, and the adaptive methods' first trial step.
  options.initial_step_s = 0.125;
  options.max_step_s = 0.125;
  return options;
}

Scenario PaperScenario() {
  Scenario s;
  s.name = "paper";
  s.vehicle_length_m = 53.0;  // the paper's timeline: docs/design-notes.md#vehicle-length
  s.buoyancy_k1_per_m = 5e-6;
  s.buoyancy_k2_per_m2 = 1e-8;
  s.buoyancy_k3_per_m3 = 1e-10;
  s.maneuver.speed_m_s = 12.0 * kKnotsToMetersPerSecond;
  s.maneuver.depth_m = {200.0 * kFeetToMeters, 400.0 * kFeetToMeters, 10.0, 560.0};
  s.maneuver.heading_rad = {0.0, 120.0 * kDegToRad, 10.0, 560.0};
  s.maneuver.duration_s = 1000.0;
  s.autopilot = DefaultAutopilotWeights();
  s.sample_time_s = 0.125;
  s.integrator = DefaultIntegratorOptions();
  return s;
}

Scenario RealisticScenario() {
  // Every figure below is derived in docs/sensor-models.md; SI (m, rad, m/s, rad/s).
  constexpr double kFt = kFeetToMeters;
  constexpr double kDegPerHour = kDegToRad / 3600.0;
  constexpr auto kUniform = NoiseDistribution::kUniform;
  constexpr auto kGaussian = NoiseDistribution::kGaussian;
  Scenario s = PaperScenario();
  const double attitude_step = 360.0 / 65536.0 * kDegToRad;  // A 16-bit binary angle.
  // Angle random walk 0.01 deg/sqrt(h) = 0.01/60 deg/sqrt(s), averaged over one sample.
  const double gyro_noise = 0.01 / 60.0 * kDegToRad / std::sqrt(s.sample_time_s);
  const double gyro_step = 1e-4 * kDegToRad;
  const double gyro_bias = 0.01 * kDegPerHour;
  s.name = "realistic";
  s.noise = {
      {MeasuredVariable::kDepth, kUniform, 0.224 * kFt, 0.05 * kFt, 0.328 * kFt},
      {MeasuredVariable::kPitch, kGaussian, 0.01 * kDegToRad, attitude_step, 0.01 * kDegToRad},
      {MeasuredVariable::kDepthRate, kGaussian, 0.051 * kFt, 0.0, 0.0},
      {MeasuredVariable::kPitchRate, kGaussian, gyro_noise, gyro_step, gyro_bias},
      {MeasuredVariable::kRoll, kGaussian, 0.01 * kDegToRad, attitude_step, 0.01 * kDegToRad},
      {MeasuredVariable::kYaw, kGaussian, 0.05 * kDegToRad, attitude_step, 0.05 * kDegToRad},
      {MeasuredVariable::kRollRate, kGaussian, gyro_noise, gyro_step, gyro_bias},
      {MeasuredVariable::kYawRate, kGaussian, gyro_noise, gyro_step, gyro_bias},
  };
  s.model_mismatch.coefficient_fraction = 0.05;
  return s;
}

}  // namespace subfdc::sim
