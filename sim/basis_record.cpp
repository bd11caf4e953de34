#include "sim/basis_record.h"

#include "sim/twin_simulation.h"

namespace subfdc::sim {

std::size_t BasisRecord::bytes() const {
  return references.capacity() * sizeof(Measurement) + samples.capacity() * sizeof(VehicleSample) +
         states.capacity() * sizeof(VehicleLoopState);
}

Scenario BasisScenario(const Scenario& scenario) {
  const Scenario defaults{};
  Scenario basis = scenario;
  basis.name = defaults.name;
  basis.faults.clear();
  basis.noise.clear();
  basis.noise_seed = defaults.noise_seed;
  basis.model_mismatch = defaults.model_mismatch;
  basis.recovery = defaults.recovery;
  return basis;
}

std::size_t BasisRecordBytes(const Scenario& scenario) {
  return scenario.SampleCount() *
         (sizeof(Measurement) + sizeof(VehicleSample) + sizeof(VehicleLoopState));
}

BasisRecord RecordBasis(const Scenario& scenario) {
  BasisRecord record;
  record.scenario = BasisScenario(scenario);
  // The twin validates the scenario and builds the plant and the autopilot exactly as every run's
  // TwinSimulation does; the loop is its basis loop's twin.
  const TwinSimulation twin(record.scenario);
  VehicleLoop loop(twin.vehicle(), twin.autopilot(), record.scenario, {}, {});
  const std::size_t count = record.scenario.SampleCount();
  record.references.reserve(count);
  record.samples.reserve(count);
  record.states.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double t_s = static_cast<double>(k) * record.scenario.sample_time_s;
    record.references.push_back(record.scenario.maneuver.At(t_s));
    record.states.push_back(loop.Snapshot());
    record.samples.push_back(loop.Step(t_s, record.references.back()));
  }
  return record;
}

}  // namespace subfdc::sim
