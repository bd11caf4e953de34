#pragma once

#include <Eigen/Dense>
#include <vector>

#include "detect/block_result.h"
#include "detect/detector_config.h"
#include "detect/group_basis.h"

namespace subfdc::detect {

/// The per-block pipeline of Fig. 1 for every group: autoscale the basis block (Section 2.B),
/// decompose it (Eq. 2), retain n_var components (Eq. 3, fixed or by parallel analysis), scale the
/// new block with the basis statistics (with a resolution configured, the basis covariance is
/// regularized as in resolution_regularization.h), T²_i (Eq. 4), T²_sum (Eq. 5), threshold (Eqs.
/// 6-7) and the decision (Section 2.E).
///
/// Everything that does not depend on the data is computed once at construction: the summary
/// thresholds for every possible n_var of every group, and the parallel-analysis noise singular
/// values for every group size. Evaluating a block therefore calls no F quantile and draws no
/// random numbers.
class BlockEvaluator {
 public:
  /// Validates `config` against `n_columns` measured columns (std::invalid_argument).
  BlockEvaluator(DetectorConfig config, int n_columns);

  /// Statistics and decision for one block; both blocks are n_obsv x n_columns, rows in time order.
  /// Index and time fields of the result are left for the caller. Throws std::invalid_argument on a
  /// shape mismatch.
  BlockResult Evaluate(const Eigen::MatrixXd& basis_block, const Eigen::MatrixXd& new_block) const;

  /// One group only (index into config().groups).
  GroupBlockResult EvaluateGroup(const Eigen::MatrixXd& basis_block,
                                 const Eigen::MatrixXd& new_block, int group) const;

  const DetectorConfig& config() const { return config_; }
  int n_columns() const { return n_columns_; }

 private:
  DetectorConfig config_;
  int n_columns_;
  std::vector<GroupContext> contexts_;
};

}  // namespace subfdc::detect
