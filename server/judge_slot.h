#pragma once
// A calibration's judge kept between requests. Building an experiment::CalibrationJudge
// simulates the calibrated scenario's no-fault basis and prepares the thresholds, milliseconds
// that every run judged by the calibration and every calibrated POST /v1/monitor repeated;
// judging with a kept one costs only the run itself.

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>

#include "experiment/robust_evaluation.h"

namespace subfdc::server {

/// The judge of one calibration job for the paper detector settings last asked of it: one judge,
/// so a calibration job holds at most one basis beside its model. Thread-safe.
class JudgeSlot {
 public:
  /// The kept judge when it was built from `calibration` (the same object) with `paper`;
  /// otherwise a new one, which is kept instead, and then `on_built` (optional) is called
  /// without the slot's lock: the owner's memory accounting learns of the new bytes. The judge
  /// holds `calibration`, so the returned pointer stays valid after the slot moves on. Throws
  /// std::invalid_argument for a null `calibration`, and what experiment::CalibrationJudge's
  /// constructor throws (settings that do not validate); nothing is kept then.
  std::shared_ptr<const experiment::CalibrationJudge> Get(
      std::shared_ptr<const experiment::Calibration> calibration,
      const experiment::DetectorSettings& paper, const std::function<void()>& on_built = {});

  /// The kept judge's bytes (experiment::CalibrationJudge::MemoryBytes), 0 before the first.
  std::size_t MemoryBytes() const;

 private:
  struct Kept;
  mutable std::mutex mutex_;
  std::shared_ptr<const Kept> kept_;
};

}  // namespace subfdc::server
