#pragma once

#include <Eigen/Dense>

namespace subfdc::detect {

/// Column statistics of one basis block, used to autoscale both the basis block and the new
/// vehicle's block of the same time window (paper Section 2.B and 2.D).
///
/// Invariants: all vectors have one entry per column; `scale(j) = max(stddev(j), std_floor(j))`;
/// `zero_scale` is true when some column has scale exactly 0 (zero spread and a zero floor), in
/// which case ApplyScaling must not be used and the block is undecidable, never NaN
/// (docs/design-notes.md#zero-spread-blocks).
struct Scaling {
  Eigen::VectorXd mean;    ///< Column means, in the columns' own units.
  Eigen::VectorXd stddev;  ///< Sample standard deviations (divisor n - 1), same units.
  Eigen::VectorXd scale;   ///< Divisor actually applied: stddev floored at the caller's floor.
  bool zero_scale = false;
};

/// Means and sample standard deviations (n - 1) of each column of `basis_block` (a column of
/// identical values gets exactly that value as mean and exactly 0 as deviation), with the
/// divisor floored column by column at `std_floor` (same units as the column, >= 0; pass the
/// sensor resolution to keep round-off-sized spreads from being blown up to unit variance).
/// Throws std::invalid_argument when the block has fewer than 2 rows or `std_floor` has the wrong
/// size or a negative or non-finite entry.
Scaling ComputeScaling(const Eigen::MatrixXd& basis_block, const Eigen::VectorXd& std_floor);

/// (block - mean) / scale column by column. Throws std::invalid_argument when the column count
/// differs from the scaling's or when `scaling.zero_scale` is set (division by zero).
Eigen::MatrixXd ApplyScaling(const Eigen::MatrixXd& block, const Scaling& scaling);

}  // namespace subfdc::detect
