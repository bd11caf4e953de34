#pragma once

#include <Eigen/Dense>

namespace subfdc::detect {

/// Principal components of one autoscaled basis block (paper Eq. 2): the SVD
/// U Sigma V^T = A / sqrt(n_obsv - 1). Singular values are in descending order; they are the
/// square roots of the eigenvalues of the block's covariance (correlation) matrix, and the columns
/// of `v` (n_meas x n_meas) are its orthonormal eigenvectors.
struct PcaModel {
  Eigen::VectorXd singular_values;
  Eigen::MatrixXd v;
  Eigen::Index n_obsv = 0;  ///< Rows of the block it came from.
};

/// The retained part of a PcaModel (paper Eq. 3): Sigma_nvar (as a vector) and P (n_meas x n_var).
struct RetainedComponents {
  Eigen::VectorXd sigma;
  Eigen::MatrixXd p;
};

/// Eq. (2) with Eigen::JacobiSVD (accurate for the small blocks used here). Throws
/// std::invalid_argument when `scaled_basis` has fewer than 2 rows or no columns.
PcaModel DecomposeBlock(const Eigen::MatrixXd& scaled_basis);

/// Eq. (3): keeps the n_var largest singular values and their vectors. Throws
/// std::invalid_argument unless 1 <= n_var <= number of columns.
RetainedComponents SelectComponents(const PcaModel& model, int n_var);

/// Numerical rank of the decomposed block with the tolerance numpy.linalg.matrix_rank uses:
/// singular values above max(rows, cols) * eps * sigma_max count. Retained components beyond the
/// rank carry only round-off, and Eq. (4) would divide by (almost) zero
/// (docs/design-notes.md#near-singular-blocks).
int NumericalRank(const PcaModel& model);

}  // namespace subfdc::detect
