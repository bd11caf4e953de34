#include "sim/twin_simulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/vehicle_loop.h"

namespace subfdc::sim {

// VehicleLoop lives in sim/vehicle_loop.h, so that the branching sweeps can resume one loop.

namespace {

const Scenario& Validated(const Scenario& scenario) {
  scenario.Validate();
  return scenario;
}

}  // namespace

TwinSimulation::TwinSimulation(const Scenario& scenario, std::shared_ptr<const BasisRecord> basis)
    : scenario_(Validated(scenario)),
      model_(ScaleToLength(NpsAuv2Definition(), scenario_.vehicle_length_m)),
      vehicle_(model_, scenario_.maneuver.speed_m_s, scenario_.BuoyancyError(),
               scenario_.actuator_dynamics),
      autopilot_(DesignAutopilot(vehicle_, scenario_.maneuver.depth_m.initial, scenario_.autopilot,
                                 scenario_.sample_time_s)),
      sample_count_(scenario_.SampleCount()) {
  if (scenario_.model_mismatch.active()) {
    real_model_.emplace(
        MismatchedDefinition(model_.vehicle(), scenario_.model_mismatch,
                             ModelMismatchSeed(scenario_.model_mismatch, scenario_.noise_seed)));
    real_vehicle_.emplace(*real_model_, scenario_.maneuver.speed_m_s, scenario_.BuoyancyError(),
                          scenario_.actuator_dynamics);
  }
  if (basis) {
    if (!(basis->scenario == BasisScenario(scenario_)) || basis->samples.size() != sample_count_ ||
        basis->references.size() != sample_count_ || basis->states.size() != sample_count_) {
      throw std::invalid_argument("TwinSimulation: the basis record is of another scenario");
    }
    record_ = std::move(basis);
  } else {
    basis_ = std::make_unique<VehicleLoop>(vehicle_, autopilot_, scenario_, std::vector<Fault>{},
                                           std::vector<NoiseSpec>{});
  }
  const auto& recovery = scenario_.recovery;
  if (recovery.enabled && recovery.speed_after_m_s) recovery_vehicle_.emplace(real_vehicle());
  real_ = std::make_unique<VehicleLoop>(recovery_vehicle_ ? *recovery_vehicle_ : real_vehicle(),
                                        autopilot_, scenario_, scenario_.faults, scenario_.noise);
  if (scenario_.noise.empty() && !real_vehicle_ && !recovery_vehicle_) {
    mirrored_ = true;
    for (const Fault& fault : scenario_.faults)
      first_fault_s_ = std::min(first_fault_s_, fault.time_s);
  }
}

TwinSimulation::~TwinSimulation() = default;

Sample TwinSimulation::Step() {
  if (done()) throw std::logic_error("TwinSimulation::Step after the last sample");
  Sample sample;
  sample.index = next_index_;
  sample.t_s = static_cast<double>(next_index_) * scenario_.sample_time_s;
  sample.reference = record_ ? record_->references[next_index_] : scenario_.maneuver.At(sample.t_s);
  // The real loop applies a fault at time f in sample k when f < t_k + dt, and at its start when
  // f <= t_k = k dt: until then it would compute what the basis loop computes. The two ends need
  // not agree to the bit (t_{k-1} + dt can be an ulp below k dt for dt = 0.1), so the mirror also
  // ends before f < t_{k+1}: the real loop is restored at a sample t_k <= f, and Restore, which
  // takes the faults before t_k as applied, keeps it.
  const double dt = scenario_.sample_time_s;
  const double next_t_s = static_cast<double>(next_index_ + 1) * dt;
  if (mirrored_ &&
      (pending_recovery_ || !(first_fault_s_ >= sample.t_s + dt && first_fault_s_ >= next_t_s))) {
    VehicleLoopState start = record_ ? record_->states[next_index_] : basis_->Snapshot();
    // A record's noise stream is of its own noise seed; the real loop, which has drawn nothing
    // yet, keeps the one of this scenario's (unused without noise, but the state is then the same).
    if (record_) start.noise = real_->Snapshot().noise;
    real_->Restore(start, sample.t_s, scenario_.faults);
    mirrored_ = false;
  }
  if (pending_recovery_ && !recovery_ && sample.t_s >= pending_recovery_->t_s) {
    SwitchToRecovery(sample.t_s);
  }
  if (recovery_vehicle_ && recovery_switch_t_s_) {
    recovery_vehicle_->set_speed_m_s(RecoverySpeedAt(sample.t_s));
  }
  if (record_) {
    sample.basis = record_->samples[next_index_];
  } else {
    sample.basis = basis_->Step(sample.t_s, sample.reference);
    ++basis_samples_simulated_;
  }
  if (mirrored_) {
    sample.real = sample.basis;
  } else {
    sample.real = real_->Step(sample.t_s, sample.reference);
    ++real_samples_simulated_;
  }
  ++next_index_;
  return sample;
}

void TwinSimulation::ScheduleRecovery(FaultKind diagnosis, double switch_t_s) {
  if (!scenario_.recovery.enabled) {
    throw std::logic_error("TwinSimulation::ScheduleRecovery without scenario.recovery.enabled");
  }
  if (!pending_recovery_) pending_recovery_ = PendingRecovery{diagnosis, switch_t_s};
}

void TwinSimulation::SwitchToRecovery(double t_s) {
  const double speed = scenario_.recovery.speed_after_m_s.value_or(scenario_.maneuver.speed_m_s);
  const ConstantSpeedVehicle design_vehicle(model_, speed, scenario_.BuoyancyError(),
                                            scenario_.actuator_dynamics);
  const FaultKind diagnosis = pending_recovery_->diagnosis;
  recovery_.emplace(DesignReconfiguredAutopilot(
      design_vehicle, scenario_.maneuver.depth_m.initial, scenario_.autopilot,
      scenario_.sample_time_s, diagnosis, real_->applied_rad(JammedSurface(diagnosis))));
  real_->Reconfigure(&*recovery_);
  recovery_switch_t_s_ = t_s;
}

double TwinSimulation::RecoverySpeedAt(double t_s) const {
  const double from = scenario_.maneuver.speed_m_s;
  const double to = scenario_.recovery.speed_after_m_s.value_or(from);
  const double change =
      std::min(scenario_.recovery.ramp_m_s2 * (t_s - *recovery_switch_t_s_), std::abs(to - from));
  return to >= from ? from + change : from - change;
}

std::vector<Sample> SimulateScenario(const Scenario& scenario,
                                     const std::function<bool(const Sample&)>& on_sample) {
  TwinSimulation simulation(scenario);
  std::vector<Sample> samples;
  samples.reserve(simulation.sample_count());
  while (!simulation.done()) {
    samples.push_back(simulation.Step());
    if (on_sample && !on_sample(samples.back())) break;
  }
  return samples;
}

}  // namespace subfdc::sim
