#include "server/judge_slot.h"

#include <stdexcept>
#include <utility>

namespace subfdc::server {

// The calibration is declared before the judge, which refers to it: it is destroyed after.
struct JudgeSlot::Kept {
  Kept(std::shared_ptr<const experiment::Calibration> c, const experiment::DetectorSettings& p)
      : calibration(std::move(c)), paper(p), judge(*calibration, paper) {}

  const std::shared_ptr<const experiment::Calibration> calibration;
  const experiment::DetectorSettings paper;
  const experiment::CalibrationJudge judge;
};

std::shared_ptr<const experiment::CalibrationJudge> JudgeSlot::Get(
    std::shared_ptr<const experiment::Calibration> calibration,
    const experiment::DetectorSettings& paper, const std::function<void()>& on_built) {
  if (!calibration) throw std::invalid_argument("JudgeSlot::Get: no calibration");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (kept_ && kept_->calibration == calibration && kept_->paper == paper) {
      return {kept_, &kept_->judge};
    }
  }
  // Built without the lock: two requests that miss together each build one, and the later
  // stays. Neither waits for the other's milliseconds.
  auto kept = std::make_shared<const Kept>(std::move(calibration), paper);
  std::shared_ptr<const Kept> replaced;  // Freed after the lock, when no request holds it.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    replaced = std::exchange(kept_, kept);
  }
  replaced.reset();
  if (on_built) on_built();
  return {kept, &kept->judge};
}

std::size_t JudgeSlot::MemoryBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return kept_ ? kept_->judge.MemoryBytes() : 0;
}

}  // namespace subfdc::server
