#include "detect/campaign_statistics.h"

#include <algorithm>

namespace subfdc::detect {
namespace {

DelayStatistics Describe(std::vector<double> delays) {
  DelayStatistics s;
  s.count = static_cast<int>(delays.size());
  if (delays.empty()) return s;
  std::sort(delays.begin(), delays.end());
  double sum = 0.0;
  for (double d : delays) sum += d;
  s.mean_s = sum / s.count;
  const std::size_t mid = delays.size() / 2;
  s.median_s = delays.size() % 2 ? delays[mid] : 0.5 * (delays[mid - 1] + delays[mid]);
  s.max_s = delays.back();
  return s;
}

}  // namespace

RunOutcome ClassifyRun(const std::optional<double>& fault_time_s, const std::string& expected_class,
                       const std::optional<double>& detection_time_s,
                       const std::string& detected_class) {
  if (!fault_time_s) return detection_time_s ? RunOutcome::kFalseAlarm : RunOutcome::kTrueNegative;
  if (!detection_time_s) return RunOutcome::kMissed;
  if (*detection_time_s < *fault_time_s) return RunOutcome::kPremature;
  return detected_class == expected_class ? RunOutcome::kCorrect : RunOutcome::kMisclassified;
}

RunRecord MakeRunRecord(std::optional<double> fault_time_s, std::string expected_class,
                        std::optional<double> detection_time_s, std::string detected_class,
                        double run_end_s) {
  RunRecord r;
  r.outcome = ClassifyRun(fault_time_s, expected_class, detection_time_s, detected_class);
  r.fault_time_s = fault_time_s;
  r.expected_class = std::move(expected_class);
  r.detection_time_s = detection_time_s;
  r.detected_class = std::move(detected_class);
  r.run_end_s = run_end_s;
  return r;
}

CampaignSummary Summarize(const std::vector<RunRecord>& records) {
  CampaignSummary s;
  s.total = static_cast<int>(records.size());
  std::vector<double> correct, misclassified;
  for (const RunRecord& r : records) {
    switch (r.outcome) {
      case RunOutcome::kCorrect:
        ++s.correct;
        correct.push_back(*r.detection_time_s - *r.fault_time_s);
        break;
      case RunOutcome::kMisclassified:
        ++s.misclassified;
        misclassified.push_back(*r.detection_time_s - *r.fault_time_s);
        break;
      case RunOutcome::kMissed:
        ++s.missed;
        break;
      case RunOutcome::kPremature:
        ++s.premature;
        break;
      case RunOutcome::kFalseAlarm:
        ++s.false_alarm;
        break;
      case RunOutcome::kTrueNegative:
        ++s.true_negative;
        break;
    }
  }
  if (s.total > 0) {
    const double n = s.total;
    s.correct_rate = s.correct / n;
    s.misclassified_rate = s.misclassified / n;
    s.missed_rate = s.missed / n;
    s.premature_rate = s.premature / n;
    s.false_alarm_rate = s.false_alarm / n;
    s.true_negative_rate = s.true_negative / n;
  }
  std::vector<double> detected = correct;
  detected.insert(detected.end(), misclassified.begin(), misclassified.end());
  s.correct_delay = Describe(std::move(correct));
  s.misclassified_delay = Describe(std::move(misclassified));
  s.detected_delay = Describe(std::move(detected));
  return s;
}

const char* ToString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCorrect:
      return "correct";
    case RunOutcome::kMisclassified:
      return "misclassified";
    case RunOutcome::kMissed:
      return "missed";
    case RunOutcome::kPremature:
      return "premature";
    case RunOutcome::kFalseAlarm:
      return "false_alarm";
    case RunOutcome::kTrueNegative:
      return "true_negative";
  }
  return "unknown";
}

}  // namespace subfdc::detect
