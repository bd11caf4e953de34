#pragma once
// Markdown tables of a calibration and its evaluation, for `subfdc evaluate --report` and the
// generated docs/robust-detection.md. Only measured numbers; no wall times (they would make the
// generated document differ from run to run).

#include <string>

#include "experiment/robust_evaluation.h"

namespace subfdc::cli {

struct RobustReportInput {
  const experiment::Calibration* calibration = nullptr;
  const experiment::Evaluation* evaluation = nullptr;
};

/// Per method: false alarms with their bound, then per jam kind the detectable runs, correct,
/// misclassified, missed, premature and unseen (found) runs, and the correct runs' delays.
std::string MethodOutcomeTable(const std::vector<experiment::MethodSummary>& summaries);

/// The calibration table (thresholds, tail fits, noise-equivalent angles), the evaluation table
/// (false alarms with their bound, outcomes among detectable jams, delays) per method, the
/// operating curves and the paper's per-block exceedances.
std::string RobustTables(const RobustReportInput& input);

/// What a case must reach, per residual method (the goals of the robust-detection work).
struct RobustGoals {
  double max_false_alarm_bound = 1e-3;  ///< With no false alarm at all.
  double min_correct = 0.995;           ///< Among the detectable jams, every kind.
  double max_median_s = 3.0;
  double max_p95_s = 10.0;  ///< 0: no such goal.
  /// Delay goals per kind for these kinds only; empty: over every kind together.
  std::vector<sim::FaultKind> delay_kinds;
};

struct RobustCaseResult {
  std::string title;
  std::string description;
  RobustGoals goals;
  experiment::Calibration calibration;
  experiment::Evaluation evaluation;
  std::string figure;  ///< The operating-curve figure, relative to the report ("" for none).
};

/// The whole of docs/robust-detection.md: prose around the tables of each case, and whether
/// each method met each goal, all from `cases`.
std::string RobustReport(const std::vector<RobustCaseResult>& cases);

}  // namespace subfdc::cli
