#include "sim/vehicle_loop.h"

#include <algorithm>

namespace subfdc::sim {

namespace {

void SortByTime(std::vector<Fault>& faults) {
  std::sort(faults.begin(), faults.end(),
            [](const Fault& a, const Fault& b) { return a.time_s < b.time_s; });
}

}  // namespace

VehicleLoop::VehicleLoop(const ConstantSpeedVehicle& vehicle, const AutopilotDesign& autopilot,
                         const Scenario& scenario, std::vector<Fault> faults,
                         std::vector<NoiseSpec> noise)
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
  SortByTime(faults_);
}

VehicleSample VehicleLoop::Step(double t_s, const Measurement& reference) {
  ApplyFaultsUpTo(t_s);
  VehicleSample out;
  out.true_measured = vehicle_.Measure(state_);
  out.measured = noise_.empty() ? out.true_measured : noise_.Measure(out.true_measured);
  const SurfaceAngles raw = reconfigured_
                                ? ReconfiguredCommand(*reconfigured_, reference, out.measured)
                                : AutopilotCommand(autopilot_, reference, out.measured);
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

void VehicleLoop::Restore(const VehicleLoopState& snapshot, double t_s,
                          const std::vector<Fault>& faults) {
  state_ = snapshot.state;
  input_ = snapshot.input;
  noise_.set_stream(snapshot.noise);
  faults_ = faults;
  SortByTime(faults_);
  next_fault_ = 0;
  while (next_fault_ < faults_.size() && faults_[next_fault_].time_s < t_s) ++next_fault_;
}

void VehicleLoop::ApplyFaultsUpTo(double t_s) {
  while (next_fault_ < faults_.size() && faults_[next_fault_].time_s <= t_s) {
    const Fault& f = faults_[next_fault_++];
    const int s = Index(JammedSurface(f.kind));
    input_.jammed[s] = true;
    if (f.angle_rad) state_(kRudderState + s) = *f.angle_rad;
  }
}

void VehicleLoop::Integrate(double from_s, double to_s) {
  if (to_s <= from_s) return;
  integrator_.Restart(from_s, state_.data());
  integrator_.AdvanceTo(to_s, state_.data());
}

}  // namespace subfdc::sim
