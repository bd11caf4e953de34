#pragma once

#include <optional>
#include <string>
#include <vector>

namespace subfdc::detect {

/// How one simulated run ended, judged against the fault that was injected.
enum class RunOutcome {
  kCorrect,        ///< Detected at or after the fault, with the injected fault's class.
  kMisclassified,  ///< Detected at or after the fault, with another class.
  kMissed,         ///< A fault was injected and nothing was detected.
  kPremature,      ///< Detected strictly before the fault time (whatever the class).
  kFalseAlarm,     ///< A detection in a run without a fault.
  kTrueNegative,   ///< No fault and no detection.
};

/// One run of a campaign. The raw detection time is optional (none = no detection); the paper's
/// convention, which records the end of the run for a missed detection (1000 s), is
/// ReportedDetectionTimeS().
struct RunRecord {
  std::optional<double> fault_time_s;  ///< None: no fault injected.
  std::string expected_class;          ///< Class of the injected fault; empty without one.
  std::optional<double> detection_time_s;
  std::string detected_class;  ///< Empty without a detection.
  double run_end_s = 0.0;      ///< End of the simulated record.
  RunOutcome outcome = RunOutcome::kTrueNegative;

  /// detection_time_s, or run_end_s when there was none (paper Section 3.B.1).
  double ReportedDetectionTimeS() const { return detection_time_s.value_or(run_end_s); }
};

/// The outcome of a run from its fault and its detection (see RunOutcome). A detection exactly at
/// the fault time counts as after it.
RunOutcome ClassifyRun(const std::optional<double>& fault_time_s, const std::string& expected_class,
                       const std::optional<double>& detection_time_s,
                       const std::string& detected_class);

/// A RunRecord with its outcome filled in by ClassifyRun.
RunRecord MakeRunRecord(std::optional<double> fault_time_s, std::string expected_class,
                        std::optional<double> detection_time_s, std::string detected_class,
                        double run_end_s);

/// Statistics of detection delays (detection time - fault time, s). All zero when count is 0.
struct DelayStatistics {
  int count = 0;
  double mean_s = 0.0;
  double median_s = 0.0;  ///< Mean of the two middle values for an even count.
  double max_s = 0.0;
};

/// Counts and rates of each outcome and the delays of a campaign. Rates are count / total runs
/// (0 for an empty campaign, never NaN).
struct CampaignSummary {
  int total = 0;
  int correct = 0, misclassified = 0, missed = 0, premature = 0, false_alarm = 0, true_negative = 0;
  double correct_rate = 0.0, misclassified_rate = 0.0, missed_rate = 0.0, premature_rate = 0.0,
         false_alarm_rate = 0.0, true_negative_rate = 0.0;
  DelayStatistics correct_delay;        ///< Correct runs (the paper's "mean time to detect").
  DelayStatistics misclassified_delay;  ///< Misclassified runs.
  DelayStatistics detected_delay;       ///< Correct and misclassified together: every detection
                                        ///< at or after its fault (premature ones have no delay).
};

CampaignSummary Summarize(const std::vector<RunRecord>& records);

/// "correct", "misclassified", "missed", "premature", "false_alarm", "true_negative".
const char* ToString(RunOutcome outcome);

}  // namespace subfdc::detect
