#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "cli/robust_execution.h"

namespace subfdc::cli {

/// `subfdc evaluate`: calibrates the residual detectors on no-fault runs and evaluates them and
/// the paper's detector on fresh seeds (experiment/robust_evaluation.h). `execution` runs the
/// calibration and evaluation seeds (nullptr: in this process); only the process given the
/// evaluation writes.
int RunEvaluateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                       const RobustExecution* execution = nullptr);

}  // namespace subfdc::cli
