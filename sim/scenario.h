#pragma once
// A scenario: everything one run of the basis and the "real" vehicle needs (vehicle, maneuver,
// autopilot weights, sampling, faults, sensors, model mismatch, integrator). SI units inside; the
// JSON form with units in every name is api/'s business.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/actuators.h"
#include "sim/autopilot.h"
#include "sim/environment.h"
#include "sim/faults.h"
#include "sim/measurement_noise.h"
#include "sim/model_mismatch.h"
#include "sim/ode_integrator.h"
#include "sim/reference_maneuver.h"

namespace subfdc::sim {

/// Limits on what one scenario may ask for, so a request cannot run unbounded.
inline constexpr double kMaxDurationS = 20000.0;
inline constexpr double kMinSampleTimeS = 0.01;
inline constexpr double kMaxSampleTimeS = 1.0;
inline constexpr double kMinLengthM = 1.0;
inline constexpr double kMaxLengthM = 200.0;
inline constexpr std::size_t kMaxFaults = 16;

/// Limits of the recovery settings (2 to 24 kn, at most 2 kn/s) [m/s, m/s^2].
inline constexpr double kMinRecoverySpeedMS = 2.0 * kKnotsToMetersPerSecond;
inline constexpr double kMaxRecoverySpeedMS = 24.0 * kKnotsToMetersPerSecond;
inline constexpr double kMaxRecoveryRampMS2 = 2.0 * kKnotsToMetersPerSecond;

/// Reconfiguration of the real vehicle's autopilot once the detector has classified a jam
/// (sim/reconfigured_autopilot.h); the run that owns the detector schedules the switch
/// (TwinSimulation::ScheduleRecovery). Off by default.
struct RecoverySettings {
  bool enabled = false;
  double delay_s = 0.0;  ///< From the classification to the switch (a crew's decision time).
  /// Speed commanded at the switch; none keeps the maneuver's speed. The constant-speed mode holds
  /// U, so U ramps to it at ramp_m_s2, stepping once per sample.
  std::optional<double> speed_after_m_s;
  double ramp_m_s2 = 0.1 * kKnotsToMetersPerSecond;  ///< In (0, kMaxRecoveryRampMS2].
  bool operator==(const RecoverySettings&) const = default;
};

struct Scenario {
  std::string name = "custom";
  double vehicle_length_m = 0.0;
  SurfaceLimits surface_limits;
  ActuatorDynamics actuator_dynamics;
  /// Cubic weight-minus-buoyancy error; its neutral depth is the maneuver's initial depth.
  double buoyancy_k1_per_m = 0.0, buoyancy_k2_per_m2 = 0.0, buoyancy_k3_per_m3 = 0.0;
  ReferenceManeuver maneuver;
  AutopilotWeights autopilot;
  double sample_time_s = 0.125;
  std::vector<Fault> faults;     ///< Injected into the real vehicle only.
  std::vector<NoiseSpec> noise;  ///< On the real vehicle's measurements only.
  std::uint64_t noise_seed = 1;
  ModelMismatch model_mismatch;  ///< Of the real vehicle; the basis and autopilot stay nominal.
  OdeIntegrator::Options integrator;
  RecoverySettings recovery;

  /// Whether noise_seed changes the run: it seeds the sensor noise and biases, and the model
  /// mismatch when that has no seed of its own.
  bool DependsOnNoiseSeed() const {
    return !noise.empty() || (model_mismatch.active() && !model_mismatch.seed);
  }
  /// Number of samples, t = 0, dt, ..., duration (the last one included).
  std::size_t SampleCount() const;
  BuoyancyErrorModel BuoyancyError() const;
  /// Throws FieldError (validation/field_error.h) naming the field, its value and the rule, with
  /// the field's path in this struct ({"faults", 3, "time_s"}, {"maneuver", "speed_m_s"}).
  void Validate() const;
  /// Every field equal (doubles exactly, so one ulp differs): what changes a run is compared.
  bool operator==(const Scenario&) const = default;
};

/// Integrator settings of the default scenario: Bogacki-Shampine's third-order formula in one fixed
/// step per 0.125 s sample (Method::kFixedStepRk3, Boost.Odeint), the step the adaptive 3(2) pair
/// of ARKODE ERKStep almost always took at relative tolerance 1e-7, without its bookkeeping
/// (docs/performance.md compares them with CVODE Adams, which restarts at order 1 every sample).
/// The tolerances (relative 1e-7, absolute scaled to each state) and the first trial step 0.125 s
/// serve the adaptive methods when a request picks one (tests/sim checks convergence against 1e-11
/// and against CVODE BDF).
OdeIntegrator::Options DefaultIntegratorOptions();

/// The paper's 12-knot maneuver (Section 3.A) on the default vehicle (README.md, "Vehicle
/// length"): 200 ft to 600 ft while turning 120 deg to starboard, 1000 s at 0.125 s, no fault.
Scenario PaperScenario();

/// The "realistic" preset: the paper's scenario with a sensor model on all eight channels and 5 %
/// coefficient mismatch of the real vehicle (seed derived from the noise seed, no weight offset).
/// docs/sensor-models.md gives every level, its source and the arithmetic to the per-sample value.
Scenario RealisticScenario();

}  // namespace subfdc::sim
