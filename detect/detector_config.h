#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace subfdc::detect {

/// A set of measured columns processed together (paper Section 2.E): its own PCA, T²_sum and
/// threshold. The paper uses {depth, pitch} -> "stern_plane_jam" and {roll, yaw} -> "rudder_jam";
/// the detector sees only column indices into the measurement matrix.
struct VariableGroup {
  std::string name;          ///< Unique among the groups.
  std::string fault_class;   ///< Decided when this group's statistic wins.
  std::vector<int> columns;  ///< Distinct indices into the measured columns.
};

/// n_var fixed for every block (Eq. 3).
struct FixedComponents {
  int n_var = 2;
  bool operator==(const FixedComponents&) const = default;
};

/// n_var chosen per block and group by the Parallel Analysis Method (Section 2.C): noise singular
/// values averaged over `num_matrices` standard-normal matrices drawn from `seed`.
struct ParallelAnalysis {
  int num_matrices = 20;
  std::uint64_t seed = 1;
  bool operator==(const ParallelAnalysis&) const = default;
};

using ComponentSelection = std::variant<FixedComponents, ParallelAnalysis>;

/// Settings of the block T² detector. Defaults are the paper's B.1 experiment except the groups,
/// which depend on the caller's column layout.
struct DetectorConfig {
  int n_obsv = 17;  ///< Samples per block (Eq. 1); must exceed every group's column count.
  ComponentSelection components = FixedComponents{2};
  double alpha = 0.05;  ///< Significance of Eq. (7), in (0, 1).
  std::vector<VariableGroup> groups;
  /// Per measured column, the least standard deviation used to scale it (column units, >= 0).
  /// Empty means 0 for every column.
  Eigen::VectorXd std_floor;
  /// Per measured column, the measurement resolution r_j (column units, >= 0): the basis block's
  /// covariance becomes Sigma + diag(r_j^2) (see resolution_regularization.h). Empty, or 0 for
  /// every column of a group, is the paper's algorithm exactly for that group.
  Eigen::VectorXd resolution;
  /// Index of the first sample of the first block; earlier samples are ignored. Blocks are
  /// consecutive and do not overlap; a trailing partial block is never evaluated.
  int first_block_start = 0;

  /// Checks every rule against a measurement matrix of `n_columns` columns; throws FieldError
  /// (validation/field_error.h) naming the field, its value and the rule broken, with the path of
  /// the field in this struct ({"groups", 1, "columns"}, {"components", "n_var"}; {} for
  /// n_columns itself).
  void Validate(int n_columns) const;

  /// std_floor, or zeros of size n_columns when it is empty.
  Eigen::VectorXd StdFloorOrZero(int n_columns) const;
  /// resolution, or zeros of size n_columns when it is empty.
  Eigen::VectorXd ResolutionOrZero(int n_columns) const;
};

}  // namespace subfdc::detect
