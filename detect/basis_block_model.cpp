#include "detect/basis_block_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "detect/classify.h"
#include "detect/t2_statistic.h"

namespace subfdc::detect {

BasisModelEvaluator::BasisModelEvaluator(DetectorConfig config, int n_columns)
    : config_(std::move(config)), n_columns_(n_columns) {
  config_.Validate(n_columns_);
  contexts_ = MakeGroupContexts(config_, n_columns_);
}

BasisBlockModel BasisModelEvaluator::Prepare(const Eigen::MatrixXd& basis_block) const {
  if (basis_block.rows() != config_.n_obsv || basis_block.cols() != n_columns_) {
    throw std::invalid_argument(
        "BasisModelEvaluator::Prepare: block is " + std::to_string(basis_block.rows()) + " x " +
        std::to_string(basis_block.cols()) + "; must be n_obsv x " +
        "n_columns = " + std::to_string(config_.n_obsv) + " x " + std::to_string(n_columns_));
  }
  BasisBlockModel out;
  for (std::size_t g = 0; g < config_.groups.size(); ++g) {
    out.groups.push_back(PrepareGroupBasis(basis_block(Eigen::all, config_.groups[g].columns),
                                           contexts_[g], config_.components));
  }
  return out;
}

BlockWorkspace BasisModelEvaluator::MakeWorkspace() const {
  BlockWorkspace w;
  const auto* fixed = std::get_if<FixedComponents>(&config_.components);
  for (const VariableGroup& group : config_.groups) {
    const Eigen::Index size = static_cast<Eigen::Index>(group.columns.size());
    w.gathered.emplace_back(config_.n_obsv, size);
    w.scaled.emplace_back(config_.n_obsv, size);
    // Parallel analysis may retain any count up to the group size: reserve the largest.
    w.projected.emplace_back(config_.n_obsv, fixed ? fixed->n_var : size);
    w.row_t2.emplace_back(config_.n_obsv);
  }
  w.results.resize(config_.groups.size());
  return w;
}

const Decision& BasisModelEvaluator::Evaluate(const BasisBlockModel& basis,
                                              const Eigen::MatrixXd& new_block, BlockWorkspace& w,
                                              Decision& decision) const {
  for (std::size_t g = 0; g < config_.groups.size(); ++g) {
    const BasisGroupModel& m = basis.groups[g];
    GroupBlockResult& r = w.results[g];
    r.status = m.status;
    r.n_var = m.n_var;
    r.threshold = m.threshold;
    r.t2_sum.reset();
    r.exceeded = false;
    if (m.status != GroupStatus::kOk) continue;
    // The operations of ApplyScaling and RowT2, into preallocated matrices.
    Eigen::MatrixXd& gathered = w.gathered[g];
    Eigen::MatrixXd& scaled = w.scaled[g];
    const std::vector<int>& columns = config_.groups[g].columns;
    for (std::size_t j = 0; j < columns.size(); ++j) {
      gathered.col(static_cast<Eigen::Index>(j)) = new_block.col(columns[j]);
    }
    scaled = (gathered.rowwise() - m.scaling.mean.transpose()).array().rowwise() /
             m.scaling.scale.transpose().array();
    Eigen::MatrixXd& z = w.projected[g];
    if (z.cols() != m.n_var) z.resize(Eigen::NoChange, m.n_var);  // Parallel analysis only.
    z.noalias() = scaled * m.components.p;
    z.array().rowwise() /= m.components.sigma.transpose().array();
    Eigen::VectorXd& row_t2 = w.row_t2[g];
    row_t2 = z.rowwise().squaredNorm();
    const double t2_sum = SummaryT2(row_t2);
    if (!row_t2.allFinite() || !std::isfinite(t2_sum)) {
      r.status = GroupStatus::kNonFinite;
      continue;
    }
    r.t2_sum = t2_sum;
    r.exceeded = t2_sum > *r.threshold;
  }
  decision = Classify(w.results, config_.groups);
  return decision;
}

}  // namespace subfdc::detect
