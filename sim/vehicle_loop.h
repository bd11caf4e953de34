#pragma once
// The closed loop of one vehicle (on its own so that it can be resumed from a snapshot): its state,
// integrator, actuators, faults and noise, stepped one sample at a time. TwinSimulation runs two
// of them; the branching campaign path (experiment/branching_sweep.h) resumes one from a saved
// VehicleLoopState to start a faulted run at its fault time without re-simulating what precedes.

#include <vector>

#include "sim/autopilot.h"
#include "sim/constant_speed_vehicle.h"
#include "sim/measurement_noise.h"
#include "sim/ode_integrator.h"
#include "sim/reconfigured_autopilot.h"
#include "sim/scenario.h"

namespace subfdc::sim {

/// One vehicle at one sample time.
struct VehicleSample {
  Measurement measured;       ///< What the sensors report (noise included) and the autopilot uses.
  Measurement true_measured;  ///< The same variables without noise.
  Vector6 nu;                 ///< Body velocity [u v w p q r].
  Vector6 eta;                ///< Position and attitude [x y z phi theta psi].
  SurfaceAngles commanded_rad;  ///< Autopilot command after saturation.
  SurfaceAngles applied_rad;    ///< Deflection acting at t_s (a jammed surface holds its angle).
};

/// Everything a VehicleLoop carries from one sample to the next, taken at a sample boundary
/// (before Step(t_s)). It holds no integrator state: every sample starts with an integrator
/// restart, so the next samples are a function of this state, the loop's faults and t_s alone.
struct VehicleLoopState {
  ConstantSpeedState state;          ///< Vehicle and surface states at t_s.
  ActuatorInput input;               ///< Last command and which surfaces are jammed.
  rng::Xoshiro256StarStar noise{0};  ///< Position of the measurement-noise stream.
};

class VehicleLoop {
 public:
  /// `vehicle` and `autopilot` must outlive the loop. Starts straight and level at the maneuver's
  /// initial depth and heading.
  VehicleLoop(const ConstantSpeedVehicle& vehicle, const AutopilotDesign& autopilot,
              const Scenario& scenario, std::vector<Fault> faults, std::vector<NoiseSpec> noise);

  /// Records the sample at t_s (faults due by t_s applied first) and integrates to t_s + dt,
  /// restarting the integrator at every fault inside the interval.
  VehicleSample Step(double t_s, const Measurement& reference);

  /// The loop's state before Step(t_s) of the next sample.
  VehicleLoopState Snapshot() const { return {state_, input_, noise_.stream()}; }

  /// Resumes from `snapshot`, taken before Step(t_s) (of this loop or of another built from the
  /// same vehicle, autopilot and scenario), with `faults` as this loop's faults from now on.
  /// Faults before t_s are taken as already applied (their jams are in snapshot.input). Does not
  /// allocate when `faults` fits the capacity of the previous fault list.
  void Restore(const VehicleLoopState& snapshot, double t_s, const std::vector<Fault>& faults);

  const OdeIntegrator& integrator() const { return integrator_; }

  /// From the next Step on, the commands come from `controller` instead of the nominal autopilot
  /// (nullptr: the nominal one again). It must outlive its use. Snapshot() does not carry it.
  void Reconfigure(const ReconfiguredAutopilot* controller) { reconfigured_ = controller; }
  /// The deflection of `s` acting now [rad] (a jammed surface's frozen angle).
  double applied_rad(Surface s) const { return state_(kRudderState + Index(s)); }

 private:
  void ApplyFaultsUpTo(double t_s);
  void Integrate(double from_s, double to_s);

  const ConstantSpeedVehicle& vehicle_;
  const AutopilotDesign& autopilot_;
  const ReconfiguredAutopilot* reconfigured_ = nullptr;
  SurfaceLimits limits_;
  double dt_;
  std::vector<Fault> faults_;
  std::size_t next_fault_ = 0;
  MeasurementNoise noise_;
  ActuatorInput input_{};
  OdeIntegrator integrator_;
  ConstantSpeedState state_;
};

}  // namespace subfdc::sim
