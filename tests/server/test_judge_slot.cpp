// The judge a calibration job keeps between requests: kept for the same calibration and
// settings, replaced for others, valid after it is replaced, and judging as a fresh judge does.

#include <gtest/gtest.h>

#include <memory>

#include "experiment/residual_detection.h"
#include "server/judge_slot.h"
#include "sim/scenario.h"

namespace subfdc::server {
namespace {

// The realistic preset cut to 100 s, calibrated on 20 + 10 runs.
std::shared_ptr<const experiment::Calibration> SmallCalibration() {
  sim::Scenario s = sim::RealisticScenario();
  s.maneuver.duration_s = 100.0;
  experiment::CalibrationSettings settings;
  settings.model_runs = 20;
  settings.threshold_runs = 10;
  return std::make_shared<const experiment::Calibration>(experiment::Calibrate(s, settings));
}

// Each method's alarm, detection and class on a rudder jam at 50 s.
std::vector<detect::RunRecord> JudgeJam(const experiment::CalibrationJudge& judge,
                                        std::vector<std::optional<double>>* alarms) {
  std::vector<detect::RunRecord> out;
  for (const auto& v : judge.JudgeRun(9001, {{sim::FaultKind::kRudderJam, 50.0, std::nullopt}})) {
    out.push_back(v.record);
    alarms->push_back(v.alarm_time_s);
  }
  return out;
}

TEST(JudgeSlot, KeepsTheJudgeForTheSameCalibrationAndSettingsAndReplacesItOtherwise) {
  const auto calibration = SmallCalibration();
  const auto paper = experiment::PaperDetectorSettings();
  JudgeSlot slot;
  int builds = 0;
  const auto count = [&builds] { ++builds; };
  EXPECT_EQ(slot.MemoryBytes(), 0u);

  const auto first = slot.Get(calibration, paper, count);
  EXPECT_EQ(builds, 1);
  EXPECT_EQ(slot.MemoryBytes(), first->MemoryBytes());
  // At least the basis (a time, two measurement vectors, the commands and the loop state at each
  // of the scenario's samples) and each run-effect model's directions and segment means and
  // scales.
  std::size_t lower = calibration->scenario.SampleCount() *
                      (sizeof(double) + 2 * sizeof(sim::Measurement) + sizeof(sim::SurfaceAngles) +
                       sizeof(sim::VehicleLoopState));
  int models = 0;
  for (const auto& model : calibration->run_effects) {
    if (!model) continue;
    ++models;
    lower += sizeof(double) * static_cast<std::size_t>(model->directions.size() +
                                                       model->mean.size() + model->scale.size());
  }
  EXPECT_EQ(models, 2);  // The default methods remove run effects from both residuals.
  EXPECT_GE(slot.MemoryBytes(), lower);

  const auto again = slot.Get(calibration, paper, count);
  EXPECT_EQ(builds, 1);
  EXPECT_EQ(again.get(), first.get());

  auto other_settings = paper;
  other_settings.alpha = paper.alpha / 2.0;
  const auto other = slot.Get(calibration, other_settings, count);
  EXPECT_EQ(builds, 2);
  EXPECT_NE(other.get(), first.get());

  // Another calibration object, even of the same scenario, is another judge.
  const auto recalibrated = std::make_shared<const experiment::Calibration>(*calibration);
  slot.Get(recalibrated, other_settings, count);
  EXPECT_EQ(builds, 3);
}

TEST(JudgeSlot, AJudgeReplacedInTheSlotKeepsItsCalibrationAndJudgesAsAFreshOne) {
  auto calibration = SmallCalibration();
  const std::weak_ptr<const experiment::Calibration> watched = calibration;
  const auto paper = experiment::PaperDetectorSettings();
  JudgeSlot slot;
  const auto kept = slot.Get(calibration, paper);
  auto other_settings = paper;
  other_settings.alpha = paper.alpha / 2.0;
  slot.Get(calibration, other_settings);  // Replaces the first judge.
  const experiment::Calibration copy = *calibration;
  calibration.reset();
  EXPECT_FALSE(watched.expired());  // The first judge now holds the calibration alone.

  // The kept judge has judged other runs before: nothing of them may carry over.
  kept->JudgeRun(9002, {});
  kept->JudgeRun(9003, {{sim::FaultKind::kSternPlaneJam, 30.0, std::nullopt}});
  std::vector<std::optional<double>> kept_alarms, fresh_alarms;
  const auto kept_records = JudgeJam(*kept, &kept_alarms);
  const auto fresh_records = JudgeJam(experiment::CalibrationJudge(copy, paper), &fresh_alarms);
  ASSERT_EQ(kept_records.size(), fresh_records.size());
  for (std::size_t j = 0; j < kept_records.size(); ++j) {
    EXPECT_EQ(kept_alarms[j], fresh_alarms[j]) << j;
    EXPECT_EQ(kept_records[j].detection_time_s, fresh_records[j].detection_time_s) << j;
    EXPECT_EQ(kept_records[j].detected_class, fresh_records[j].detected_class) << j;
  }
  // The jam is found: the test judges something.
  EXPECT_TRUE(kept_records.front().detection_time_s.has_value());
}

TEST(JudgeSlot, SettingsThatDoNotValidateOrNoCalibrationThrowAndKeepNothing) {
  const auto calibration = SmallCalibration();
  auto bad = experiment::PaperDetectorSettings();
  bad.alpha = 2.0;
  JudgeSlot slot;
  EXPECT_THROW(slot.Get(calibration, bad), std::invalid_argument);
  EXPECT_THROW(slot.Get(nullptr, experiment::PaperDetectorSettings()), std::invalid_argument);
  EXPECT_EQ(slot.MemoryBytes(), 0u);
}

}  // namespace
}  // namespace subfdc::server
