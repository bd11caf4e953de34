#include "cli/calibrate_command.h"

#include <limits>
#include <thread>

#include "api/calibration_json.h"
#include "cli/calibration_file.h"
#include "cli/calibration_flags.h"
#include "cli/progress.h"
#include "cli/request_flags.h"
#include "flags/flag_reader.h"

namespace subfdc::cli {

namespace {

struct CalibrateOptions {
  experiment::RunRequest request = experiment::PaperRunRequest();
  experiment::CalibrationSettings calibration;
  std::string out;
  std::size_t calibration_memory_bytes = experiment::CalibrationOptions{}.max_kept_residual_bytes;
  RunControl control;
  bool help = false;
};

std::string Usage() {
  return R"(usage: subfdc calibrate [request flags] [options] --out FILE.json

Calibrates the residual detectors on no-fault runs of the scenario the request flags describe
(its faults are ignored): the whitening model on --model-runs seeds from --calibration-seed, the
thresholds on the next --threshold-runs seeds. Writes the full model (every whitening segment,
threshold and calibration maximum) to FILE.json, which `subfdc evaluate --calibration FILE.json`
reuses, and prints its summary (JSON) on stdout.
  --out FILE.json          where the model goes (required)
)" + CalibrationFlagsUsage() +
         RunControlUsage() + RequestFlagsUsage();
}

CalibrateOptions Parse(const std::vector<std::string>& args) {
  CalibrateOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--out") {
      o.out = r.Value();
    } else if (ApplyCalibrationFlag(r, o.calibration) ||
               ApplyCalibrationMemoryFlag(r, o.calibration_memory_bytes)) {
    } else if (ApplyRunControlFlag(r, o.control)) {
    } else if (!ApplyRequestFlag(r, o.request)) {
      r.Unknown();
    }
  }
  if (!o.help && o.out.empty()) throw flags::UsageError("--out FILE.json is required");
  return o;
}

}  // namespace

int RunCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                        const RobustExecution* execution) {
  const CalibrateOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  o.request.Validate();
  // Through the wire form, as the server reads it: the stored model then reloads to the same
  // doubles (a default such as 0.25 deg in radians need not survive deg -> rad -> deg).
  const api::CalibrationRequest request =
      api::ParseCalibrationRequest(api::CalibrationRequestToJson(o.request.scenario, o.calibration),
                                   std::numeric_limits<std::size_t>::max());
  experiment::Calibration calibration;
  {
    ProgressLine progress(err, "calibration runs", !o.control.quiet);
    auto options = ReportingTo<experiment::CalibrationOptions>(progress, o.control.threads);
    options.max_kept_residual_bytes = o.calibration_memory_bytes;
    if (!execution) {
      calibration = experiment::Calibrate(request.scenario, request.settings, options);
    } else if (auto mine =
                   execution->calibrate(request.scenario, request.settings, options, false)) {
      calibration = std::move(*mine);
    } else {
      return 0;  // Another process writes.
    }
  }
  WriteCalibrationFile(calibration, o.out);
  out << api::CalibrationSummaryToJson(calibration).dump(2) << "\n";
  return 0;
}

}  // namespace subfdc::cli
