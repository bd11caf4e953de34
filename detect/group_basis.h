#pragma once
// The basis side of the pipeline for one variable group and one block, in the order of the
// paper's Fig. 1: scale (autoscaling, Eq. 1; Sigma + diag(r^2) when a resolution is set),
// decompose (SVD, Eq. 2), select (n_var fixed or by parallel analysis, Eq. 3). Shared by the
// streaming BlockEvaluator and the precomputed-basis BasisModelEvaluator, so both run the same
// operations in the same order.

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "detect/autoscale.h"
#include "detect/block_result.h"
#include "detect/detector_config.h"
#include "detect/pca.h"

namespace subfdc::detect {

/// What a group needs from the configuration, computed once per detector.
struct GroupContext {
  Eigen::VectorXd std_floor;              ///< Floors of the group's columns.
  Eigen::VectorXd resolution;             ///< Resolutions of the group's columns.
  bool regularized = false;               ///< Some resolution > 0: Sigma + diag(r^2).
  std::vector<double> summary_threshold;  ///< Eq. (6) indexed by n_var; entry 0 unused.
  Eigen::VectorXd noise_singular_values;  ///< Parallel analysis only.
};

/// One context per group of a validated `config` over `n_columns` measured columns.
std::vector<GroupContext> MakeGroupContexts(const DetectorConfig& config, int n_columns);

/// A group's basis model for one block: everything the new data's T^2 needs.
struct BasisGroupModel {
  /// kOk, or kZeroVariance / kRankDeficient when the basis block alone makes the group undefined.
  GroupStatus status = GroupStatus::kOk;
  int n_var = 0;
  std::optional<double> threshold;
  Scaling scaling;                ///< Valid unless kZeroVariance.
  RetainedComponents components;  ///< Valid when kOk.
};

/// Scale, decompose and select for the group's columns of one basis block (n_obsv rows).
BasisGroupModel PrepareGroupBasis(const Eigen::MatrixXd& group_basis, const GroupContext& context,
                                  const ComponentSelection& components);

}  // namespace subfdc::detect
