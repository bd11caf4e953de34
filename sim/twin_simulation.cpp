#include "sim/twin_simulation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "sim/ode_integrator.h"

namespace subfdc::sim {

/// The closed loop of one vehicle: its state, integrator, actuators, faults and noise.
class VehicleLoop {
 public:
  VehicleLoop(const ConstantSpeedVehicle& vehicle, const AutopilotDesign& autopilot,
              const Scenario& scenario, std::vector<Fault> faults, std::vector<NoiseSpec> noise)
      : vehicle_(vehicle),
        autopilot_(autopilot),
        limits_(scenario.surface_limits),
        dt_(scenario.sample_time_s),
        faults_(std::move(faults)),
        noise_(std::move(noise), scenario.noise_seed),
        integrator_(
            kConstantSpeedStateSize,
            [this](double, const double* x, double* x_dot) {
              Eigen::Map<ConstantSpeedState> out(x_dot);
              out = vehicle_.Derivative(Eigen::Map<const ConstantSpeedState>(x), input_);
            },
            scenario.integrator),
        state_(ConstantSpeedVehicle::Level(scenario.maneuver.depth_m.initial,
                                           scenario.maneuver.heading_rad.initial)) {
    std::sort(faults_.begin(), faults_.end(),
              [](const Fault& a, const Fault& b) { return a.time_s < b.time_s; });
  }

  /// Records the sample at t_s and integrates to t_s + dt.
  VehicleSample Step(double t_s, const Measurement& reference) {
    ApplyFaultsUpTo(t_s);
    VehicleSample out;
    out.true_measured = vehicle_.Measure(state_);
    out.measured = noise_.empty() ? out.true_measured : out.true_measured + noise_.Next();
    const SurfaceAngles raw = AutopilotCommand(autopilot_, reference, out.measured);
    for (int s = 0; s < kSurfaceCount; ++s) {
      const double limit = limits_.max_deflection_rad[s];
      double command = std::clamp(raw[s], -limit, limit);
      const auto& dyn = vehicle_.actuator_dynamics();
      if (dyn.time_constant_s == 0.0 && dyn.rate_limit_rad_s > 0.0) {
        const double step = dyn.rate_limit_rad_s * dt_;
        const double previous = state_(kRudderState + s);
        command = std::clamp(command, previous - step, previous + step);
      }
      out.commanded_rad[s] = command;
      input_.command_rad[s] = command;
      if (!input_.jammed[s] && dyn.time_constant_s == 0.0) state_(kRudderState + s) = command;
    }
    out.nu = vehicle_.BodyVelocity(state_);
    out.eta = state_.segment<6>(kNorth);
    for (int s = 0; s < kSurfaceCount; ++s) out.applied_rad[s] = state_(kRudderState + s);

    // Integrate to the next sample, restarting at each fault inside the interval.
    const double t_end = t_s + dt_;
    double t = t_s;
    while (next_fault_ < faults_.size() && faults_[next_fault_].time_s < t_end) {
      const double t_fault = faults_[next_fault_].time_s;
      Integrate(t, t_fault);
      t = t_fault;
      ApplyFaultsUpTo(t);
    }
    Integrate(t, t_end);
    return out;
  }

 private:
  void ApplyFaultsUpTo(double t_s) {
    while (next_fault_ < faults_.size() && faults_[next_fault_].time_s <= t_s) {
      const Fault& f = faults_[next_fault_++];
      const int s = Index(JammedSurface(f.kind));
      input_.jammed[s] = true;
      if (f.angle_rad) state_(kRudderState + s) = *f.angle_rad;
    }
  }

  void Integrate(double from_s, double to_s) {
    if (to_s <= from_s) return;
    integrator_.Restart(from_s, state_.data());
    integrator_.AdvanceTo(to_s, state_.data());
  }

  const ConstantSpeedVehicle& vehicle_;
  const AutopilotDesign& autopilot_;
  SurfaceLimits limits_;
  double dt_;
  std::vector<Fault> faults_;
  std::size_t next_fault_ = 0;
  MeasurementNoise noise_;
  ActuatorInput input_{};
  OdeIntegrator integrator_;
  ConstantSpeedState state_;
};

namespace {

const Scenario& Validated(const Scenario& scenario) {
  scenario.Validate();
  return scenario;
}

}  // namespace

TwinSimulation::TwinSimulation(const Scenario& scenario)
    : scenario_(Validated(scenario)),
      model_(ScaleToLength(NpsAuv2Definition(), scenario_.vehicle_length_m)),
      vehicle_(model_, scenario_.maneuver.speed_m_s, scenario_.BuoyancyError(),
               scenario_.actuator_dynamics),
      autopilot_(DesignAutopilot(vehicle_, scenario_.maneuver.depth_m.initial, scenario_.autopilot,
                                 scenario_.sample_time_s)),
      sample_count_(scenario_.SampleCount()) {
  basis_ = std::make_unique<VehicleLoop>(vehicle_, autopilot_, scenario_, std::vector<Fault>{},
                                         std::vector<NoiseSpec>{});
  real_ = std::make_unique<VehicleLoop>(vehicle_, autopilot_, scenario_, scenario_.faults,
                                        scenario_.noise);
}

TwinSimulation::~TwinSimulation() = default;

Sample TwinSimulation::Step() {
  if (done()) throw std::logic_error("TwinSimulation::Step after the last sample");
  Sample sample;
  sample.index = next_index_;
  sample.t_s = static_cast<double>(next_index_) * scenario_.sample_time_s;
  sample.reference = scenario_.maneuver.At(sample.t_s);
  sample.basis = basis_->Step(sample.t_s, sample.reference);
  sample.real = real_->Step(sample.t_s, sample.reference);
  ++next_index_;
  return sample;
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
