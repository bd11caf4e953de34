#pragma once
// The basis vehicle's whole run, recorded once and read by every run of the same scenario apart
// from what acts on the real vehicle alone. The basis loop flies the nominal model on exact
// measurements with no fault, so faults, sensors, the noise seed, model mismatch and recovery
// (sim/scenario.h) do not change one bit of it; everything else does. A TwinSimulation given a
// record reads its basis samples from it instead of stepping the basis loop, and, where the real
// vehicle repeats the basis until its first fault, starts the real loop from the recorded state at
// the fault's sample: the run's samples are the same bits as without the record, for about half
// of the vehicle steps (docs/performance.md, "The recorded basis").

#include <cstddef>
#include <vector>

#include "sim/scenario.h"
#include "sim/vehicle_loop.h"

namespace subfdc::sim {

struct BasisRecord {
  /// BasisScenario() of every scenario the record serves.
  Scenario scenario;
  /// The reference at t_k = k dt, k = 0 .. SampleCount() - 1.
  std::vector<Measurement> references;
  /// The basis loop's sample k.
  std::vector<VehicleSample> samples;
  /// The basis loop's state before sample k.
  std::vector<VehicleLoopState> states;

  /// The memory the three sample vectors take.
  std::size_t bytes() const;
};

/// `scenario` with what acts on the real vehicle alone set to its default: faults, noise,
/// noise_seed, model_mismatch and recovery, and the name. Two scenarios have the same basis run
/// when their BasisScenario()s compare equal (Scenario::operator==; a field that is +0 in one and
/// -0 in the other compares equal).
Scenario BasisScenario(const Scenario& scenario);

/// The memory RecordBasis(scenario) will take, before recording it.
std::size_t BasisRecordBytes(const Scenario& scenario);

/// Simulates the basis vehicle of `scenario` over the whole maneuver, as TwinSimulation's basis
/// loop does. Throws what TwinSimulation throws: std::invalid_argument for a bad scenario,
/// RiccatiError when the autopilot cannot be designed, OdeIntegrationError or std::domain_error
/// if the basis leaves the model's domain.
BasisRecord RecordBasis(const Scenario& scenario);

}  // namespace subfdc::sim
