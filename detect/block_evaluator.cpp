#include "detect/block_evaluator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "detect/autoscale.h"
#include "detect/classify.h"
#include "detect/t2_statistic.h"

namespace subfdc::detect {

BlockEvaluator::BlockEvaluator(DetectorConfig config, int n_columns)
    : config_(std::move(config)), n_columns_(n_columns) {
  config_.Validate(n_columns_);
  contexts_ = MakeGroupContexts(config_, n_columns_);
}

GroupBlockResult BlockEvaluator::EvaluateGroup(const Eigen::MatrixXd& basis_block,
                                               const Eigen::MatrixXd& new_block, int group) const {
  const VariableGroup& g = config_.groups.at(group);
  const BasisGroupModel m =
      PrepareGroupBasis(basis_block(Eigen::all, g.columns), contexts_[group], config_.components);
  GroupBlockResult r;
  r.status = m.status;
  r.n_var = m.n_var;
  r.threshold = m.threshold;
  if (m.status != GroupStatus::kOk) return r;
  Eigen::VectorXd row_t2 =
      RowT2(ApplyScaling(new_block(Eigen::all, g.columns), m.scaling), m.components);
  const double t2_sum = SummaryT2(row_t2);
  if (!row_t2.allFinite() || !std::isfinite(t2_sum)) {
    r.status = GroupStatus::kNonFinite;
    return r;
  }
  r.row_t2 = std::move(row_t2);
  r.t2_sum = t2_sum;
  r.exceeded = t2_sum > *r.threshold;
  return r;
}

BlockResult BlockEvaluator::Evaluate(const Eigen::MatrixXd& basis_block,
                                     const Eigen::MatrixXd& new_block) const {
  if (basis_block.rows() != config_.n_obsv || new_block.rows() != config_.n_obsv ||
      basis_block.cols() != n_columns_ || new_block.cols() != n_columns_) {
    throw std::invalid_argument(
        "BlockEvaluator::Evaluate: blocks are " + std::to_string(basis_block.rows()) + " x " +
        std::to_string(basis_block.cols()) + " and " + std::to_string(new_block.rows()) + " x " +
        std::to_string(new_block.cols()) + "; both must be n_obsv x n_columns = " +
        std::to_string(config_.n_obsv) + " x " + std::to_string(n_columns_));
  }
  BlockResult result;
  result.groups.reserve(config_.groups.size());
  for (int g = 0; g < static_cast<int>(config_.groups.size()); ++g) {
    result.groups.push_back(EvaluateGroup(basis_block, new_block, g));
  }
  result.decision = Classify(result.groups, config_.groups);
  return result;
}

}  // namespace subfdc::detect
