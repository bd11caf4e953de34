#include "detect/block_evaluator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "detect/autoscale.h"
#include "detect/classify.h"
#include "detect/parallel_analysis.h"
#include "detect/pca.h"
#include "detect/resolution_regularization.h"
#include "detect/t2_statistic.h"
#include "detect/threshold.h"

namespace subfdc::detect {

BlockEvaluator::BlockEvaluator(DetectorConfig config, int n_columns)
    : config_(std::move(config)), n_columns_(n_columns) {
  config_.Validate(n_columns_);
  const Eigen::VectorXd floor = config_.StdFloorOrZero(n_columns_);
  const Eigen::VectorXd resolution = config_.ResolutionOrZero(n_columns_);
  const auto* pa = std::get_if<ParallelAnalysis>(&config_.components);
  for (const VariableGroup& group : config_.groups) {
    GroupContext ctx;
    const int size = static_cast<int>(group.columns.size());
    ctx.std_floor = floor(group.columns);
    ctx.resolution = resolution(group.columns);
    ctx.regularized = (ctx.resolution.array() > 0.0).any();
    ctx.summary_threshold.assign(size + 1, 0.0);
    for (int n_var = 1; n_var <= size; ++n_var) {
      ctx.summary_threshold[n_var] = SummaryThreshold(n_var, config_.n_obsv, config_.alpha);
    }
    if (pa) {
      ctx.noise_singular_values =
          NoiseSingularValues(config_.n_obsv, size, pa->num_matrices, pa->seed);
    }
    contexts_.push_back(std::move(ctx));
  }
}

GroupBlockResult BlockEvaluator::EvaluateGroup(const Eigen::MatrixXd& basis_block,
                                               const Eigen::MatrixXd& new_block, int group) const {
  const VariableGroup& g = config_.groups.at(group);
  const GroupContext& ctx = contexts_[group];
  const auto* fixed = std::get_if<FixedComponents>(&config_.components);

  GroupBlockResult r;
  if (fixed) {
    r.n_var = fixed->n_var;
    r.threshold = ctx.summary_threshold[r.n_var];
  }
  const Eigen::MatrixXd basis = basis_block(Eigen::all, g.columns);
  // A group without resolution runs the paper's steps exactly (bit for bit).
  const Scaling scaling = ctx.regularized
                              ? ComputeRegularizedScaling(basis, ctx.std_floor, ctx.resolution)
                              : ComputeScaling(basis, ctx.std_floor);
  if (scaling.zero_scale) {
    r.status = GroupStatus::kZeroVariance;
    return r;
  }
  const PcaModel model = ctx.regularized
                             ? DecomposeRegularizedBlock(ApplyScaling(basis, scaling),
                                                         ScaledResolution(ctx.resolution, scaling))
                             : DecomposeBlock(ApplyScaling(basis, scaling));
  if (!fixed) {
    r.n_var = ParallelAnalysisComponentCount(model.singular_values, ctx.noise_singular_values);
    r.threshold = ctx.summary_threshold[r.n_var];
  }
  if (r.n_var > NumericalRank(model)) {
    r.status = GroupStatus::kRankDeficient;
    return r;
  }
  Eigen::VectorXd row_t2 = RowT2(ApplyScaling(new_block(Eigen::all, g.columns), scaling),
                                 SelectComponents(model, r.n_var));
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
