// One run with detection, and the campaigns over it.

#include <gtest/gtest.h>

#include "experiment/campaign.h"
#include "experiment/run_experiment.h"

namespace subfdc::experiment {
namespace {

RunRequest JamRequest(sim::FaultKind kind, double time_s) {
  RunRequest request = PaperRunRequest();
  request.scenario.faults = {{kind, time_s, std::nullopt}};
  return request;
}

TEST(RunExperiment, PaperSternPlaneJamIsDetectedAndClassified) {
  const RunResult r = RunExperiment(JamRequest(sim::FaultKind::kSternPlaneJam, 250.0));
  ASSERT_TRUE(r.detection.has_value());
  EXPECT_GE(r.detection->t_s, 250.0);
  EXPECT_LT(r.detection->t_s, 250.0 + 30.0);
  EXPECT_EQ(r.record.detected_class, "stern_plane_jam");
  EXPECT_EQ(r.record.outcome, detect::RunOutcome::kCorrect);
  EXPECT_EQ(r.samples.size(), 8001u);
  EXPECT_EQ(r.blocks.size(), 8001u / 17u);
}

TEST(RunExperiment, PaperRudderJamIsDetectedAndClassified) {
  const RunResult r = RunExperiment(JamRequest(sim::FaultKind::kRudderJam, 250.0));
  ASSERT_TRUE(r.detection.has_value());
  EXPECT_EQ(r.record.detected_class, "rudder_jam");
  EXPECT_EQ(r.record.outcome, detect::RunOutcome::kCorrect);
}

TEST(RunExperiment, NoFaultNoNoiseNeverDetects) {
  const RunResult r = RunExperiment(PaperRunRequest());
  EXPECT_FALSE(r.detection.has_value());
  EXPECT_EQ(r.record.outcome, detect::RunOutcome::kTrueNegative);
  EXPECT_DOUBLE_EQ(r.record.ReportedDetectionTimeS(), 1000.0);
}

TEST(RunExperiment, StopAtDetectionKeepsTheRecord) {
  const RunRequest request = JamRequest(sim::FaultKind::kSternPlaneJam, 250.0);
  const RunResult full = RunExperiment(request);
  RunOptions options;
  options.keep_samples = false;
  options.stop_at_detection = true;
  const RunResult early = RunExperiment(request, options);
  EXPECT_LT(early.samples_simulated, full.samples_simulated);
  EXPECT_EQ(early.record.detection_time_s, full.record.detection_time_s);
  EXPECT_EQ(early.record.detected_class, full.record.detected_class);
  EXPECT_EQ(early.record.run_end_s, full.record.run_end_s);
}

}  // namespace
}  // namespace subfdc::experiment
