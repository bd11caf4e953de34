#pragma once
// How the real vehicle fared after a jam, with or without the reconfigured autopilot: the figures
// of a run's recovery section, accumulated sample by sample from the true (noise-free) motion.

#include <optional>
#include <string>
#include <vector>

#include "experiment/spread.h"
#include "sim/twin_simulation.h"

namespace subfdc::experiment {

/// Half-width of the depth band a recovered vehicle must return to and stay in [m] (50 ft).
inline constexpr double kRecoveryBandM = 50.0 * sim::kFeetToMeters;

struct RecoveryOutcome {
  std::optional<double> switch_t_s;  ///< The sample the reconfigured controller took over; none.
  /// The class whose controller flew after the switch (FaultKindName), empty without a switch.
  std::string controller;
  std::optional<double> frozen_angle_rad;  ///< The angle that controller held the surface at.
  double speed_after_m_s = 0.0;            ///< The speed the run ends at (the recovery speed).
  double from_t_s = 0.0;  ///< Start of the figures below: the first fault's time (0 without).
  double peak_depth_error_m = 0.0;  ///< max |depth - reference depth| from from_t_s on.
  /// max |depth - reference depth| from from_t_s until the switch (to the end without one): the
  /// share of the peak that the detection and decision delay leave to the jam alone.
  double depth_error_before_switch_m = 0.0;
  double peak_pitch_rad = 0.0;          ///< max |pitch| from from_t_s on.
  double peak_roll_rad = 0.0;           ///< max |roll| from from_t_s on.
  double peak_heading_error_rad = 0.0;  ///< max |heading - reference|, wrapped, from from_t_s.
  /// max |heading - reference|, wrapped, from from_t_s until the switch (to the end without one).
  double heading_error_before_switch_rad = 0.0;
  double final_heading_error_rad = 0.0;  ///< Signed (reference - heading) at the last sample.
  double final_depth_error_m = 0.0;      ///< Signed (depth - reference) at the last sample.
  /// Time from the switch (from from_t_s without one) until the depth error enters the band of
  /// kRecoveryBandM and stays in it to the end of the run: 0 if it never left after that origin;
  /// none if the run ends outside the band.
  std::optional<double> return_within_band_s;
};

/// The recovery figures of a campaign's runs (those with a recovery section and no error).
struct RecoverySummary {
  int runs = 0;
  int switched = 0;             ///< Runs whose controller switched.
  int matching_controller = 0;  ///< Switched to the controller of the injected jam's class.
  int back_within_band = 0;     ///< Runs that end inside the band (return_within_band_s set).
  Spread peak_depth_error_m, depth_error_before_switch_m;
  Spread peak_heading_error_rad, heading_error_before_switch_rad;
  Spread return_within_band_s;  ///< Over the runs that end inside the band.
};

/// One run's recovery section and the class of the jam injected in it (empty without one).
struct RecoveredRun {
  const RecoveryOutcome* outcome = nullptr;
  std::string expected_class;
};
RecoverySummary SummarizeRecovery(const std::vector<RecoveredRun>& runs);

/// Accumulates a RecoveryOutcome over the samples of one run, in order.
class RecoveryMonitor {
 public:
  explicit RecoveryMonitor(double from_t_s) { outcome_.from_t_s = from_t_s; }
  /// `switch_t_s`: the reconfigured controller's first sample, once it is known (none before).
  void Add(const sim::Sample& sample, const std::optional<double>& switch_t_s);
  /// The figures so far, with the switch as `simulation` reports it.
  RecoveryOutcome Finish(const sim::TwinSimulation& simulation) const;

 private:
  RecoveryOutcome outcome_;
  std::optional<double> last_outside_t_s_;  ///< Last sample outside the band, from from_t_s on.
  std::optional<double> last_t_s_;
  double last_speed_m_s_ = 0.0;
};

}  // namespace subfdc::experiment
