#include "cli/calibration_flags.h"

#include <algorithm>
#include <thread>

#include "experiment/csv_text.h"

namespace subfdc::cli {

bool ApplyCalibrationFlag(flags::FlagReader& r, experiment::CalibrationSettings& settings) {
  const std::string& f = r.flag();
  if (f == "--calibration-seed") {
    settings.first_seed = flags::ParseNumber<std::uint64_t>(f, r.Value());
  } else if (f == "--model-runs") {
    settings.model_runs = flags::ParseNumber<int>(f, r.Value());
  } else if (f == "--threshold-runs") {
    settings.threshold_runs = flags::ParseNumber<int>(f, r.Value());
  } else if (f == "--false-alarm") {
    settings.false_alarm_per_run = flags::ParseNumber<double>(f, r.Value());
  } else {
    return false;
  }
  return true;
}

bool ApplyCalibrationMemoryFlag(flags::FlagReader& r, std::size_t& bytes) {
  const std::string& f = r.flag();
  if (f != "--calibration-memory-bytes") return false;
  // The bound and the parse of the server's option of the same name (flags::OptionTable).
  bytes = static_cast<std::size_t>(flags::ParseInRange<long long>(f, r.Value(), 0, 1LL << 40));
  return true;
}

std::string CalibrationFlagsUsage(const experiment::CalibrationSettings& defaults) {
  return "  --calibration-seed N     first calibration seed (default " +
         std::to_string(defaults.first_seed) +
         ")\n"
         "  --model-runs N           runs for the whitening model (default " +
         std::to_string(defaults.model_runs) +
         ")\n"
         "  --threshold-runs N       runs for the thresholds (default " +
         std::to_string(defaults.threshold_runs) +
         ")\n"
         "  --false-alarm P          target false-alarm probability per run (default " +
         experiment::FormatNumber(defaults.false_alarm_per_run) +
         ")\n"
         "  --calibration-memory-bytes N\n"
         "                           memory for the model runs' residuals, which the second pass\n"
         "                           reads instead of simulating those runs again (1 MiB a run of\n"
         "                           1000 s; 0: none; the result is the same; default " +
         std::to_string(experiment::CalibrationOptions{}.max_kept_residual_bytes) + ")\n";
}

bool ApplyEvaluationFlag(flags::FlagReader& r, experiment::EvaluationSettings& settings) {
  const std::string& f = r.flag();
  if (f == "--first-seed") {
    settings.first_seed = flags::ParseNumber<std::uint64_t>(f, r.Value());
  } else if (f == "--seeds") {
    settings.seeds = flags::ParseNumber<int>(f, r.Value());
  } else if (f == "--fault-seeds") {
    settings.fault_seeds = flags::ParseNumber<int>(f, r.Value());
  } else {
    return false;
  }
  return true;
}

std::string EvaluationFlagsUsage(const experiment::EvaluationSettings& defaults) {
  return "  --first-seed N           first evaluation seed (default " +
         std::to_string(defaults.first_seed) +
         ")\n"
         "  --seeds N                evaluation seeds, one no-fault run each (default " +
         std::to_string(defaults.seeds) +
         ")\n"
         "  --fault-seeds N          the first N of them also get one run per jam (default " +
         (defaults.fault_seeds ? std::to_string(*defaults.fault_seeds) : std::string("all")) +
         ")\n";
}

RunControl::RunControl()
    : threads(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {}

bool ApplyRunControlFlag(flags::FlagReader& r, RunControl& control) {
  const std::string& f = r.flag();
  if (f == "--threads") {
    const std::string text = r.Value();
    control.threads = flags::ParseNumber<int>(f, text);
    if (control.threads < 1) flags::Reject(f, text, "must be >= 1");
  } else if (f == "--quiet") {
    r.NoValue();
    control.quiet = true;
  } else {
    return false;
  }
  return true;
}

std::string RunControlUsage() {
  return "  --threads N              worker threads (default: the number of cores)\n"
         "  --quiet                  no progress line\n";
}

}  // namespace subfdc::cli
