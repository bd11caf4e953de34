#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "cli/robust_execution.h"

namespace subfdc::cli {

/// `subfdc calibrate`: calibrates the residual detectors on no-fault runs of a scenario and
/// writes the full model (api/calibration_json.h) for `subfdc evaluate --calibration` and
/// POST /v1/runs with detector.calibration_id to reuse. `execution` runs the calibration runs
/// (nullptr: in this process); only the process given the calibration writes.
int RunCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                        const RobustExecution* execution = nullptr);

}  // namespace subfdc::cli
