#include <gtest/gtest.h>

#include <cmath>

#include "detect/campaign_statistics.h"

namespace subfdc::detect {
namespace {

TEST(ClassifyRun, EveryOutcome) {
  EXPECT_EQ(ClassifyRun(250.0, "stern", 254.0, "stern"), RunOutcome::kCorrect);
  EXPECT_EQ(ClassifyRun(250.0, "stern", 250.0, "stern"), RunOutcome::kCorrect);  // At the fault.
  EXPECT_EQ(ClassifyRun(250.0, "stern", 254.0, "rudder"), RunOutcome::kMisclassified);
  EXPECT_EQ(ClassifyRun(250.0, "stern", std::nullopt, ""), RunOutcome::kMissed);
  EXPECT_EQ(ClassifyRun(250.0, "stern", 249.9, "stern"), RunOutcome::kPremature);
  EXPECT_EQ(ClassifyRun(std::nullopt, "", 100.0, "rudder"), RunOutcome::kFalseAlarm);
  EXPECT_EQ(ClassifyRun(std::nullopt, "", std::nullopt, ""), RunOutcome::kTrueNegative);
}

TEST(RunRecord, PaperConventionForMissedRuns) {
  const RunRecord missed = MakeRunRecord(300.0, "stern", std::nullopt, "", 1000.0);
  EXPECT_EQ(missed.outcome, RunOutcome::kMissed);
  EXPECT_FALSE(missed.detection_time_s.has_value());
  EXPECT_DOUBLE_EQ(missed.ReportedDetectionTimeS(), 1000.0);
  EXPECT_DOUBLE_EQ(MakeRunRecord(300.0, "stern", 304.25, "stern", 1000.0).ReportedDetectionTimeS(),
                   304.25);
}

// Delays by hand: correct 4, 2, 6, 1 -> mean 3.25, median 3, max 6; misclassified 8, 12.4 ->
// mean 10.2, median 10.2, max 12.4; detected (all six) -> mean 33.4 / 6, median (4 + 6) / 2 = 5.
TEST(Summarize, CountsRatesAndDelays) {
  std::vector<RunRecord> r = {MakeRunRecord(100, "s", 104, "s", 1000),
                              MakeRunRecord(100, "s", 102, "s", 1000),
                              MakeRunRecord(100, "s", 106, "s", 1000),
                              MakeRunRecord(100, "s", 101, "s", 1000),
                              MakeRunRecord(100, "s", 108, "r", 1000),
                              MakeRunRecord(100, "s", 112.4, "r", 1000),
                              MakeRunRecord(100, "s", std::nullopt, "", 1000),
                              MakeRunRecord(100, "s", 50, "r", 1000),
                              MakeRunRecord(std::nullopt, "", 70, "r", 1000),
                              MakeRunRecord(std::nullopt, "", std::nullopt, "", 1000)};
  const CampaignSummary s = Summarize(r);
  EXPECT_EQ(s.total, 10);
  EXPECT_EQ(s.correct, 4);
  EXPECT_EQ(s.misclassified, 2);
  EXPECT_EQ(s.missed, 1);
  EXPECT_EQ(s.premature, 1);
  EXPECT_EQ(s.false_alarm, 1);
  EXPECT_EQ(s.true_negative, 1);
  EXPECT_DOUBLE_EQ(s.correct_rate, 0.4);
  EXPECT_DOUBLE_EQ(s.misclassified_rate, 0.2);
  EXPECT_DOUBLE_EQ(s.missed_rate + s.premature_rate + s.false_alarm_rate + s.true_negative_rate,
                   0.4);
  EXPECT_EQ(s.correct_delay.count, 4);
  EXPECT_DOUBLE_EQ(s.correct_delay.mean_s, 3.25);
  EXPECT_DOUBLE_EQ(s.correct_delay.median_s, 3.0);
  EXPECT_DOUBLE_EQ(s.correct_delay.max_s, 6.0);
  EXPECT_NEAR(s.misclassified_delay.mean_s, 10.2, 1e-12);
  EXPECT_NEAR(s.misclassified_delay.median_s, 10.2, 1e-12);
  EXPECT_NEAR(s.misclassified_delay.max_s, 12.4, 1e-12);
  EXPECT_EQ(s.detected_delay.count, 6);
  EXPECT_NEAR(s.detected_delay.mean_s, 33.4 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.detected_delay.median_s, 5.0);
}

TEST(Summarize, EmptyCampaignHasNoNaN) {
  const CampaignSummary s = Summarize({});
  EXPECT_EQ(s.total, 0);
  for (double x : {s.correct_rate, s.missed_rate, s.false_alarm_rate, s.correct_delay.mean_s,
                   s.detected_delay.median_s}) {
    EXPECT_TRUE(std::isfinite(x));
    EXPECT_EQ(x, 0.0);
  }
}

}  // namespace
}  // namespace subfdc::detect
