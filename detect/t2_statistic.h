#pragma once

#include <Eigen/Dense>
#include <limits>

#include "detect/pca.h"

namespace subfdc::detect {

/// Floor applied to each T²_i inside the logarithm of Eq. (5): the smallest positive normal
/// double. A row exactly at the basis mean (or orthogonal to P) has T²_i = 0 and ln 0 = -inf;
/// flooring keeps T²_sum finite (that row contributes about -708) and changes no representable
/// non-zero T²_i other than subnormal ones.
inline constexpr double kRowT2Floor = std::numeric_limits<double>::min();

/// Eq. (4) for every row x_i of the scaled new block: T²_i = x_i^T P Sigma^-2 P^T x_i
/// = || Sigma^-1 P^T x_i ||^2 (dimensionless). Throws std::invalid_argument when the column count
/// differs from P's rows or some retained singular value is not positive.
Eigen::VectorXd RowT2(const Eigen::MatrixXd& scaled_new_block, const RetainedComponents& pca);

/// Eq. (5): sum over the block of ln(max(T²_i, kRowT2Floor)).
double SummaryT2(const Eigen::VectorXd& row_t2);

}  // namespace subfdc::detect
