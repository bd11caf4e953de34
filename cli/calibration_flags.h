#pragma once
// The flags that shape a calibration of the residual detectors and an evaluation of them, shared by
// `subfdc calibrate`, `subfdc evaluate` and `subfdc robust-report`.

#include <string>

#include "experiment/residual_detection.h"
#include "experiment/robust_evaluation.h"
#include "flags/flag_reader.h"

namespace subfdc::cli {

/// If the reader's current flag is --calibration-seed, --model-runs, --threshold-runs or
/// --false-alarm, applies it to `settings` and returns true. Throws flags::UsageError for a bad
/// value.
bool ApplyCalibrationFlag(flags::FlagReader& reader, experiment::CalibrationSettings& settings);

/// If the reader's current flag is --calibration-memory-bytes, applies it to `bytes` (for
/// experiment::CalibrationOptions::max_kept_residual_bytes) and returns true. Not a setting: it
/// changes how much a calibration simulates twice, never its result.
bool ApplyCalibrationMemoryFlag(flags::FlagReader& reader, std::size_t& bytes);

/// Help text for the calibration flags and --calibration-memory-bytes, each default printed from
/// `defaults` and experiment::CalibrationOptions{}.
std::string CalibrationFlagsUsage(
    const experiment::CalibrationSettings& defaults = experiment::CalibrationSettings{});

/// If the reader's current flag is --first-seed, --seeds or --fault-seeds, applies it to
/// `settings` and returns true. Throws flags::UsageError for a bad value.
bool ApplyEvaluationFlag(flags::FlagReader& reader, experiment::EvaluationSettings& settings);

/// Help text for those flags, each default printed from `defaults` (the command's own).
std::string EvaluationFlagsUsage(const experiment::EvaluationSettings& defaults);

/// Flags that steer any Monte Carlo command: --threads N (>= 1) and --quiet.
struct RunControl {
  int threads;
  bool quiet = false;
  RunControl();
};
/// If the reader's current flag is --threads or --quiet, applies it and returns true.
bool ApplyRunControlFlag(flags::FlagReader& reader, RunControl& control);
std::string RunControlUsage();

}  // namespace subfdc::cli
