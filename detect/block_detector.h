#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "detect/block_evaluator.h"
#include "detect/block_result.h"
#include "detect/detector_config.h"

namespace subfdc::detect {

/// The first block that decided a fault.
struct Detection {
  int block_index = 0;
  double t_s = 0.0;  ///< t_end_s of that block: the paper's detection time (its phase adds up to
                     ///< one block to a delay: docs/design-notes.md#block-phase).
  int group = -1;
  std::string fault_class;
};

/// Streaming detector: fed one pair of samples (basis vehicle, real vehicle) at a time, it
/// returns a BlockResult each time a block of n_obsv samples completes. Samples with index below
/// config.first_block_start are counted but ignored. Blocks keep being evaluated after the first
/// detection (for plots); first_detection() keeps the first one.
///
/// The block buffers are sized once at construction: Push copies a row into them and allocates
/// nothing until a block completes.
class BlockDetector {
 public:
  /// A row of any inner stride (a row of a column-major matrix binds without a copy).
  using RowRef = Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;

  /// Throws std::invalid_argument when `config` breaks a rule for `n_columns` columns.
  BlockDetector(DetectorConfig config, int n_columns);

  /// Adds one sample; `basis_row` and `new_row` have n_columns entries, all finite, and `t_s` is
  /// finite and greater than the previous sample's. Throws std::invalid_argument otherwise (the
  /// sample is then not consumed).
  std::optional<BlockResult> Push(const RowRef& basis_row, const RowRef& new_row, double t_s);

  const std::optional<Detection>& first_detection() const { return first_detection_; }
  long samples_seen() const { return samples_seen_; }
  int blocks_completed() const { return blocks_completed_; }
  const DetectorConfig& config() const { return evaluator_.config(); }

  /// Back to the state right after construction (thresholds and noise values are kept).
  void Reset();

 private:
  BlockEvaluator evaluator_;
  Eigen::MatrixXd basis_buffer_;
  Eigen::MatrixXd new_buffer_;
  int fill_ = 0;
  double block_t_start_s_ = 0.0;
  std::optional<double> last_t_s_;
  long samples_seen_ = 0;
  int blocks_completed_ = 0;
  std::optional<Detection> first_detection_;
};

/// All blocks of a whole record and its first detection.
struct DetectionRun {
  std::vector<BlockResult> blocks;
  std::optional<Detection> detection;
};

/// BlockDetector over whole matrices: `basis` and `real` are n_samples x n_columns, `t_s` has
/// n_samples entries. Throws std::invalid_argument on a shape mismatch or a bad configuration.
DetectionRun DetectAll(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& real,
                       const Eigen::VectorXd& t_s, const DetectorConfig& config);

}  // namespace subfdc::detect
