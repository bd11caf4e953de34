#pragma once
// Calibration and evaluation as bytes, for subfdc-mpi's processes (cluster/byte_codec.h gives
// the value layouts):
//
//   calibration run    index u64; per residual source its residual matrix; per surface the
//                      jitter sum f64; jitter samples f64; maxima vector (experiment::
//                      CalibrationRunData: what one run gives its pass's fit)
//   calibration fits   per source: whitening, run-effect flag u8 and, when 1, segment_samples
//                      i32, channels i32, mean, scale, directions matrices, variances, leftover
//                      vectors; corrected whitening. Per surface the noise-equivalent angle f64;
//                      the method count u64, each method's maxima vector, Gumbel location f64,
//                      scale f64 and threshold f64. A whitening is segment_samples i32 and a
//                      segment count u64 (0: not estimated), each segment's mean, static
//                      whitener, intercept, transition and innovation whitener.
//   evaluation share   run count u64, each run: seed u64, kind opt-u8, fault_time_s opt-f64,
//                      undetectable u8, jam_angle_rad f64, healthy_departure_rad f64, per source
//                      signature_snr f64, verdict count u32 and the verdicts, curve count u32 and
//                      per curve its opt-f64 alarm times; then the paper's block count i64 and
//                      its per-group exceedance counts (u64 count, i64 each).
//
// A calibration's fits carry no scenario or settings: every process has them from the same
// flags.

#include <functional>
#include <string>
#include <string_view>

#include "experiment/residual_detection.h"
#include "experiment/robust_evaluation.h"

namespace subfdc::cluster {

/// Appends calibration run `index` and its data to `bytes`.
void AppendCalibrationRun(std::string& bytes, std::size_t index,
                          const experiment::CalibrationRunData& data);

/// Each run AppendCalibrationRun wrote to `bytes`, in order, to on_run(index, data). Throws
/// std::invalid_argument naming the byte offset when the bytes are truncated or hold a size
/// they cannot.
void ForEachCalibrationRun(
    std::string_view bytes,
    const std::function<void(std::size_t, experiment::CalibrationRunData&&)>& on_run);

/// What `calibration` has fitted: whitening, run-effect models, corrected whitening,
/// noise-equivalent angles, and each method's maxima, Gumbel fit and threshold.
std::string EncodeCalibrationFits(const experiment::Calibration& calibration);

/// Sets what EncodeCalibrationFits wrote into `calibration`, whose scenario, settings and
/// methods are already those of the encoded one. Throws std::invalid_argument for bad bytes or
/// a method count other than calibration's.
void DecodeCalibrationFits(std::string_view bytes, experiment::Calibration& calibration);

/// A share of an evaluation: its runs and the paper's block counts.
std::string EncodeEvaluationShare(const experiment::Evaluation& share);

/// An Evaluation holding only the runs and block counts EncodeEvaluationShare wrote (settings,
/// names and summaries empty). Throws std::invalid_argument for bad bytes.
experiment::Evaluation DecodeEvaluationShare(std::string_view bytes);

}  // namespace subfdc::cluster
