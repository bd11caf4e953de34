#include "cli/evaluate_command.h"

#include <chrono>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "cli/calibration_file.h"
#include "cli/calibration_flags.h"
#include "cli/progress.h"
#include "cli/request_flags.h"
#include "cli/robust_report.h"
#include "experiment/robust_evaluation.h"
#include "flags/flag_reader.h"

namespace subfdc::cli {

namespace {

struct EvaluateOptions {
  experiment::RunRequest request = experiment::PaperRunRequest();
  experiment::CalibrationSettings calibration;
  experiment::EvaluationSettings evaluation;
  std::string report;
  std::string calibration_file;  ///< --calibration: reuse a stored calibration.
  std::size_t calibration_memory_bytes = experiment::CalibrationOptions{}.max_kept_residual_bytes;
  RunControl control;
  bool help = false;
};

std::string Usage() {
  return R"(usage: subfdc evaluate [request flags] [options]

Calibrates the residual detectors on no-fault runs of the scenario (the whitening model on
--model-runs seeds from --calibration-seed, the thresholds on the next --threshold-runs seeds),
then evaluates them and the paper's block detector on --seeds fresh seeds: per seed one no-fault
run, and for the first --fault-seeds seeds one stern plane, rudder and bow plane jam each at a
time drawn uniformly in 50-550 s. Prints
false alarms with their one-sided 95 % Clopper-Pearson bound, correct, misclassified, missed and
premature runs among the detectable jams, jams no sensor could see, and delays (median, 95th
percentile, max) per method.
  --calibration FILE.json  reuse the calibration `subfdc calibrate` wrote (its scenario; the
                           request flags and calibration options are then not used)
)" + CalibrationFlagsUsage() +
         EvaluationFlagsUsage(experiment::EvaluationSettings{}) +
         "  --report FILE.md         also write the tables as Markdown\n" + RunControlUsage() +
         RequestFlagsUsage();
}

EvaluateOptions Parse(const std::vector<std::string>& args) {
  EvaluateOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--calibration") {
      o.calibration_file = r.Value();
    } else if (ApplyCalibrationFlag(r, o.calibration) ||
               ApplyCalibrationMemoryFlag(r, o.calibration_memory_bytes)) {
    } else if (ApplyEvaluationFlag(r, o.evaluation)) {
    } else if (f == "--report") {
      o.report = r.Value();
    } else if (ApplyRunControlFlag(r, o.control)) {
    } else if (!ApplyRequestFlag(r, o.request)) {
      r.Unknown();
    }
  }
  return o;
}

}  // namespace

int RunEvaluateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                       const RobustExecution* execution) {
  EvaluateOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  o.request.Validate();
  o.calibration.Validate();
  o.evaluation.paper = o.request.detector;
  o.evaluation.Validate();
  const auto start = std::chrono::steady_clock::now();
  experiment::Calibration calibration;
  {
    ProgressLine progress(err, "calibration runs", !o.control.quiet);
    auto options = ReportingTo<experiment::CalibrationOptions>(progress, o.control.threads);
    options.max_kept_residual_bytes = o.calibration_memory_bytes;
    if (!o.calibration_file.empty()) {
      calibration = ReadCalibrationFile(o.calibration_file);
    } else if (!execution) {
      calibration = experiment::Calibrate(o.request.scenario, o.calibration, options);
    } else {
      // Every process evaluates, so every process needs the calibration.
      calibration = *execution->calibrate(o.request.scenario, o.calibration, options, true);
    }
  }
  const double calibration_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  experiment::Evaluation evaluation;
  {
    ProgressLine progress(err, "evaluation seeds", !o.control.quiet);
    auto options = ReportingTo<experiment::EvaluationOptions>(progress, o.control.threads);
    if (!execution) {
      evaluation = experiment::Evaluate(calibration, o.evaluation, options);
    } else if (auto mine = execution->evaluate(calibration, o.evaluation, options)) {
      evaluation = std::move(*mine);
    } else {
      return 0;  // Another process writes.
    }
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const RobustReportInput input{&calibration, &evaluation};
  out << RobustTables(input) << "\ncalibration " << calibration_s << " s, total " << total_s
      << " s wall on ";
  if (execution && execution->processes > 1) out << execution->processes << " processes of ";
  out << o.control.threads << " threads";
  if (execution && execution->detail) out << execution->detail();
  out << "\n";
  if (!o.report.empty()) {
    std::ofstream file(o.report);
    file << RobustTables(input);
    if (!file) {
      err << "subfdc evaluate: cannot write " << o.report << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace subfdc::cli
