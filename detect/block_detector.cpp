#include "detect/block_detector.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::detect {

BlockDetector::BlockDetector(DetectorConfig config, int n_columns)
    : evaluator_(std::move(config), n_columns),
      basis_buffer_(evaluator_.config().n_obsv, n_columns),
      new_buffer_(evaluator_.config().n_obsv, n_columns) {}

std::optional<BlockResult> BlockDetector::Push(const RowRef& basis_row, const RowRef& new_row,
                                               double t_s) {
  const int n_columns = evaluator_.n_columns();
  if (basis_row.size() != n_columns || new_row.size() != n_columns) {
    throw std::invalid_argument("BlockDetector::Push: sample " + std::to_string(samples_seen_) +
                                " has " + std::to_string(basis_row.size()) + " basis and " +
                                std::to_string(new_row.size()) + " new values; expected " +
                                std::to_string(n_columns));
  }
  if (!basis_row.allFinite() || !new_row.allFinite()) {
    throw std::invalid_argument("BlockDetector::Push: sample " + std::to_string(samples_seen_) +
                                " holds a non-finite value");
  }
  if (!std::isfinite(t_s) || (last_t_s_ && !(t_s > *last_t_s_))) {
    throw std::invalid_argument("BlockDetector::Push: sample " + std::to_string(samples_seen_) +
                                " has t_s = " + std::to_string(t_s) +
                                "; times must be finite and strictly increasing");
  }
  last_t_s_ = t_s;
  const long sample = samples_seen_++;
  if (sample < evaluator_.config().first_block_start) return std::nullopt;

  if (fill_ == 0) block_t_start_s_ = t_s;
  basis_buffer_.row(fill_) = basis_row;
  new_buffer_.row(fill_) = new_row;
  if (++fill_ < evaluator_.config().n_obsv) return std::nullopt;

  fill_ = 0;
  BlockResult result = evaluator_.Evaluate(basis_buffer_, new_buffer_);
  result.index = blocks_completed_++;
  result.last_sample = sample;
  result.first_sample = sample - evaluator_.config().n_obsv + 1;
  result.t_start_s = block_t_start_s_;
  result.t_end_s = t_s;
  if (!first_detection_ && result.decision.kind == DecisionKind::kFault) {
    first_detection_ =
        Detection{result.index, result.t_end_s, result.decision.group, result.decision.fault_class};
  }
  return result;
}

void BlockDetector::Reset() {
  fill_ = 0;
  block_t_start_s_ = 0.0;
  last_t_s_.reset();
  samples_seen_ = 0;
  blocks_completed_ = 0;
  first_detection_.reset();
}

DetectionRun DetectAll(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& real,
                       const Eigen::VectorXd& t_s, const DetectorConfig& config) {
  if (basis.rows() != real.rows() || basis.cols() != real.cols() || t_s.size() != basis.rows()) {
    throw std::invalid_argument("DetectAll: basis is " + std::to_string(basis.rows()) + " x " +
                                std::to_string(basis.cols()) + ", real is " +
                                std::to_string(real.rows()) + " x " + std::to_string(real.cols()) +
                                " and t_s has " + std::to_string(t_s.size()) +
                                " entries; they must agree");
  }
  BlockDetector detector(config, static_cast<int>(basis.cols()));
  DetectionRun run;
  const long usable = basis.rows() - config.first_block_start;
  if (usable > 0) run.blocks.reserve(usable / config.n_obsv);
  for (Eigen::Index i = 0; i < basis.rows(); ++i) {
    if (auto block = detector.Push(basis.row(i), real.row(i), t_s(i))) {
      run.blocks.push_back(std::move(*block));
    }
  }
  run.detection = detector.first_detection();
  return run;
}

}  // namespace subfdc::detect
