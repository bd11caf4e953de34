#include "experiment/recovery_outcome.h"

#include <algorithm>
#include <cmath>

namespace subfdc::experiment {

namespace {

using sim::Index;
using sim::MeasuredVariable;

}  // namespace

void RecoveryMonitor::Add(const sim::Sample& sample) {
  last_speed_m_s_ = sample.real.nu.head<3>().norm();
  if (sample.t_s < outcome_.from_t_s) return;
  const auto& y = sample.real.true_measured;
  const auto& ref = sample.reference;
  const double depth_error =
      y(Index(MeasuredVariable::kDepth)) - ref(Index(MeasuredVariable::kDepth));
  const double heading_error = std::remainder(
      ref(Index(MeasuredVariable::kYaw)) - y(Index(MeasuredVariable::kYaw)), 2.0 * sim::kPi);
  auto& o = outcome_;
  o.peak_depth_error_m = std::max(o.peak_depth_error_m, std::abs(depth_error));
  o.peak_pitch_rad = std::max(o.peak_pitch_rad, std::abs(y(Index(MeasuredVariable::kPitch))));
  o.peak_roll_rad = std::max(o.peak_roll_rad, std::abs(y(Index(MeasuredVariable::kRoll))));
  o.peak_heading_error_rad = std::max(o.peak_heading_error_rad, std::abs(heading_error));
  o.final_heading_error_rad = heading_error;
  o.final_depth_error_m = depth_error;
  if (std::abs(depth_error) > kRecoveryBandM) last_outside_t_s_ = sample.t_s;
  last_t_s_ = sample.t_s;
}

RecoveryOutcome RecoveryMonitor::Finish(const sim::TwinSimulation& simulation) const {
  RecoveryOutcome o = outcome_;
  o.switch_t_s = simulation.recovery_switch_t_s();
  if (const auto* controller = simulation.recovery_controller()) {
    o.controller = std::string(sim::FaultKindName(controller->diagnosis));
    o.frozen_angle_rad = controller->frozen_angle_rad;
  }
  o.speed_after_m_s = last_speed_m_s_;
  const double origin = o.switch_t_s.value_or(o.from_t_s);
  if (!last_outside_t_s_) {
    o.return_within_band_s = 0.0;
  } else if (last_t_s_ && *last_outside_t_s_ < *last_t_s_) {
    // The band is entered at the sample after the last one outside it.
    const double dt = simulation.scenario().sample_time_s;
    o.return_within_band_s = std::max(0.0, *last_outside_t_s_ + dt - origin);
  }
  return o;
}

}  // namespace subfdc::experiment
