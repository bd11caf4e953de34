#include "experiment/recovery_outcome.h"

#include <algorithm>
#include <cmath>

#include "sim/wrap_angle.h"

namespace subfdc::experiment {

namespace {

using sim::Index;
using sim::MeasuredVariable;

}  // namespace

void RecoveryMonitor::Add(const sim::Sample& sample, const std::optional<double>& switch_t_s) {
  last_speed_m_s_ = sample.real.nu.head<3>().norm();
  if (sample.t_s < outcome_.from_t_s) return;
  const auto& y = sample.real.true_measured;
  const auto& ref = sample.reference;
  const double depth_error =
      y(Index(MeasuredVariable::kDepth)) - ref(Index(MeasuredVariable::kDepth));
  const double heading_error =
      sim::WrapAngle(ref(Index(MeasuredVariable::kYaw)) - y(Index(MeasuredVariable::kYaw)));
  auto& o = outcome_;
  o.peak_depth_error_m = std::max(o.peak_depth_error_m, std::abs(depth_error));
  o.peak_pitch_rad = std::max(o.peak_pitch_rad, std::abs(y(Index(MeasuredVariable::kPitch))));
  o.peak_roll_rad = std::max(o.peak_roll_rad, std::abs(y(Index(MeasuredVariable::kRoll))));
  o.peak_heading_error_rad = std::max(o.peak_heading_error_rad, std::abs(heading_error));
  if (!switch_t_s || sample.t_s < *switch_t_s) {
    o.depth_error_before_switch_m = std::max(o.depth_error_before_switch_m, std::abs(depth_error));
    o.heading_error_before_switch_rad =
        std::max(o.heading_error_before_switch_rad, std::abs(heading_error));
  }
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

RecoverySummary SummarizeRecovery(const std::vector<RecoveredRun>& runs) {
  RecoverySummary s;
  std::vector<double> peak_depth, depth_before, peak_heading, heading_before, returns;
  for (const RecoveredRun& run : runs) {
    const RecoveryOutcome& o = *run.outcome;
    ++s.runs;
    if (o.switch_t_s) ++s.switched;
    if (o.switch_t_s && !run.expected_class.empty() && o.controller == run.expected_class) {
      ++s.matching_controller;
    }
    peak_depth.push_back(o.peak_depth_error_m);
    depth_before.push_back(o.depth_error_before_switch_m);
    peak_heading.push_back(o.peak_heading_error_rad);
    heading_before.push_back(o.heading_error_before_switch_rad);
    if (o.return_within_band_s) {
      ++s.back_within_band;
      returns.push_back(*o.return_within_band_s);
    }
  }
  s.peak_depth_error_m = SpreadOf(std::move(peak_depth));
  s.depth_error_before_switch_m = SpreadOf(std::move(depth_before));
  s.peak_heading_error_rad = SpreadOf(std::move(peak_heading));
  s.heading_error_before_switch_rad = SpreadOf(std::move(heading_before));
  s.return_within_band_s = SpreadOf(std::move(returns));
  return s;
}

}  // namespace subfdc::experiment
