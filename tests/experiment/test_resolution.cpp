// The measurement-resolution regularization on the paper's experiment: a jam in the steady tail
// of the maneuver changes nothing the sensors can resolve and must not be "detected"; a jam
// mid-maneuver still is.

#include <gtest/gtest.h>

#include "experiment/run_experiment.h"
#include "sim/environment.h"

namespace subfdc::experiment {
namespace {

RunRequest SternJam(double time_s, double duration_s, bool with_resolution) {
  RunRequest request = PaperRunRequest();
  request.scenario.faults = {{sim::FaultKind::kSternPlaneJam, time_s, std::nullopt}};
  request.scenario.maneuver.duration_s = duration_s;
  if (with_resolution) {
    // 0.01 ft on depth and 0.01 deg on the angles: coarse for a real sensor, far above the
    // 1e-7 ft and 1e-6 deg by which the steady-state jam moves the vehicle.
    auto& r = request.detector.resolution;
    r(sim::Index(sim::MeasuredVariable::kDepth)) = 0.01 * sim::kFeetToMeters;
    for (const auto v : {sim::MeasuredVariable::kPitch, sim::MeasuredVariable::kRoll,
                         sim::MeasuredVariable::kYaw}) {
      r(sim::Index(v)) = 0.01 * sim::kDegToRad;
    }
  }
  return request;
}

RunOptions RecordOnly() {
  RunOptions options;
  options.keep_samples = false;
  return options;
}

TEST(Resolution, SteadyStateJamIsOnlyDetectedWithoutResolution) {
  const RunResult plain = RunExperiment(SternJam(600.0, 620.0, false), RecordOnly());
  ASSERT_TRUE(plain.detection.has_value());  // The round-off "detection" this option removes.
  EXPECT_LT(plain.detection->t_s, 610.0);

  const RunResult regularized = RunExperiment(SternJam(600.0, 620.0, true), RecordOnly());
  EXPECT_FALSE(regularized.detection.has_value());
  EXPECT_EQ(regularized.record.outcome, detect::RunOutcome::kMissed);
}

TEST(Resolution, MidManeuverJamIsStillDetectedAndClassified) {
  const RunResult r = RunExperiment(SternJam(250.0, 300.0, true), RecordOnly());
  ASSERT_TRUE(r.detection.has_value());
  EXPECT_GE(r.detection->t_s, 250.0);
  EXPECT_LT(r.detection->t_s, 280.0);
  EXPECT_EQ(r.record.outcome, detect::RunOutcome::kCorrect);
}

}  // namespace
}  // namespace subfdc::experiment
