#pragma once
// Where `subfdc calibrate` and `subfdc evaluate` run their Monte Carlo seeds: by default in this
// process (experiment::Calibrate and experiment::Evaluate on --threads threads); subfdc-mpi
// spreads them over MPI processes.

#include <functional>
#include <optional>
#include <string>

#include "experiment/residual_detection.h"
#include "experiment/robust_evaluation.h"

namespace subfdc::cli {

struct RobustExecution {
  /// Calibrates (every process gets the same scenario and settings). Returns the calibration in
  /// every process when `everywhere` (an evaluation follows), else only in the process that
  /// writes the outputs (nullopt in the others).
  std::function<std::optional<experiment::Calibration>(
      const sim::Scenario& scenario, const experiment::CalibrationSettings& settings,
      const experiment::CalibrationOptions& options, bool everywhere)>
      calibrate;
  /// Evaluates: the whole evaluation in the process that writes the outputs, nullopt in the
  /// others.
  std::function<std::optional<experiment::Evaluation>(
      const experiment::Calibration& calibration, const experiment::EvaluationSettings& settings,
      const experiment::EvaluationOptions& options)>
      evaluate;
  int processes = 1;  ///< For the wall-time line: processes of --threads threads each.
  /// When set, appended to evaluate's wall-time line (what travelled between processes).
  std::function<std::string()> detail;
};

}  // namespace subfdc::cli
