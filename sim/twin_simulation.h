#pragma once
// One run of the paper's experiment: the basis vehicle (healthy model, exact measurements) and the
// "real" vehicle (faults, sensor model, optionally a mismatched model: sim/model_mismatch.h) fly
// the same reference commands, each with its own autopilot loop and integrator; the autopilot of
// both is designed on the nominal model. Without noise and mismatch, the two are identical bit for
// bit until the first fault, because they execute the same operations on the same numbers.
//
// Each sample k at t_k = k dt: measure (noise added for the real vehicle), compute the autopilot
// command, saturate it, jam any surface whose fault time has come (at its angle at that instant, or
// at the fault's angle), then integrate to t_{k+1} with the command held. Every sample boundary,
// and every fault time inside a sample, is an integrator restart point.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "sim/autopilot.h"
#include "sim/basis_record.h"
#include "sim/constant_speed_vehicle.h"
#include "sim/reconfigured_autopilot.h"
#include "sim/scenario.h"
#include "sim/vehicle_loop.h"

namespace subfdc::sim {

struct Sample {
  std::size_t index = 0;
  double t_s = 0.0;
  Measurement reference;
  VehicleSample basis;
  VehicleSample real;
};

class TwinSimulation {
 public:
  /// Validates the scenario (std::invalid_argument naming the field) and designs the autopilot.
  /// With `basis` (sim/basis_record.h), the basis samples are read from it instead of simulated;
  /// std::invalid_argument unless basis->scenario == BasisScenario(scenario).
  explicit TwinSimulation(const Scenario& scenario,
                          std::shared_ptr<const BasisRecord> basis = nullptr);
  ~TwinSimulation();
  TwinSimulation(const TwinSimulation&) = delete;
  TwinSimulation& operator=(const TwinSimulation&) = delete;

  const Scenario& scenario() const { return scenario_; }
  const AutopilotDesign& autopilot() const { return autopilot_; }
  /// The nominal vehicle the basis loop flies, for loops resumed from a snapshot (the branching
  /// sweeps of experiment/).
  const ConstantSpeedVehicle& vehicle() const { return vehicle_; }
  /// The vehicle the real loop flies: vehicle() itself without model mismatch.
  const ConstantSpeedVehicle& real_vehicle() const {
    return real_vehicle_ ? *real_vehicle_ : vehicle_;
  }
  std::size_t sample_count() const { return sample_count_; }
  bool done() const { return next_index_ >= sample_count_; }

  /// Switches the real vehicle's autopilot to the controller reconfigured for `diagnosis`
  /// (sim/reconfigured_autopilot.h) at the first sample at or after switch_t_s. It is designed on
  /// the nominal model at scenario.recovery's speed (the maneuver's without one), with the
  /// diagnosed surface frozen at its deflection at that sample: the jam angle when the diagnosis
  /// is right, the surface's angle of the moment when it is wrong (the paper's detector estimates
  /// no angle). From the switch on, U ramps to the recovery speed. Only the first call counts.
  /// Throws std::logic_error unless scenario.recovery.enabled.
  void ScheduleRecovery(FaultKind diagnosis, double switch_t_s);
  /// The controller the real vehicle flies since the switch; nullptr before.
  const ReconfiguredAutopilot* recovery_controller() const {
    return recovery_ ? &*recovery_ : nullptr;
  }
  /// The time of the switch's sample, once it has happened.
  std::optional<double> recovery_switch_t_s() const { return recovery_switch_t_s_; }

  /// How many samples each loop has simulated so far: fewer than Step() calls where the basis
  /// comes from a record or the real vehicle repeats the basis (the mirror below).
  std::size_t basis_samples_simulated() const { return basis_samples_simulated_; }
  std::size_t real_samples_simulated() const { return real_samples_simulated_; }

  /// The next sample; afterwards both vehicles have been integrated to the following sample time.
  /// Throws std::logic_error when done, OdeIntegrationError or std::domain_error if a vehicle's
  /// motion leaves the model's domain.
  Sample Step();

 private:
  Scenario scenario_;
  NpsAuvModel model_;
  ConstantSpeedVehicle vehicle_;
  AutopilotDesign autopilot_;
  std::optional<NpsAuvModel> real_model_;  ///< Only under model mismatch.
  std::optional<ConstantSpeedVehicle> real_vehicle_;
  std::size_t sample_count_;
  std::size_t next_index_ = 0;
  /// Only under recovery with a speed change: the real loop's vehicle, whose U is ramped.
  std::optional<ConstantSpeedVehicle> recovery_vehicle_;
  struct PendingRecovery {
    FaultKind diagnosis;
    double t_s;
  };
  std::optional<PendingRecovery> pending_recovery_;
  std::optional<ReconfiguredAutopilot> recovery_;
  std::optional<double> recovery_switch_t_s_;
  std::shared_ptr<const BasisRecord> record_;
  std::unique_ptr<VehicleLoop> basis_;  ///< Only without record_.
  std::unique_ptr<VehicleLoop> real_;
  /// Without noise, model mismatch or a recovery speed the real vehicle is the basis vehicle
  /// until its first fault (see the file header): while `mirrored_`, the real loop is not stepped
  /// and its samples are the basis loop's; it starts from the basis loop's state at the sample
  /// whose interval holds the first fault, or at a pending recovery switch.
  bool mirrored_ = false;
  std::size_t basis_samples_simulated_ = 0;
  std::size_t real_samples_simulated_ = 0;
  double first_fault_s_ = std::numeric_limits<double>::infinity();

  void SwitchToRecovery(double t_s);
  double RecoverySpeedAt(double t_s) const;
};

/// Runs the whole scenario. `on_sample` (optional) sees each sample as it is made and may return
/// false to stop early; the samples so far are returned.
std::vector<Sample> SimulateScenario(const Scenario& scenario,
                                     const std::function<bool(const Sample&)>& on_sample = {});

}  // namespace subfdc::sim
