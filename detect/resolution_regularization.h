#pragma once
// Measurement-resolution regularization of the basis block's covariance (an extension, off by
// default; not in the paper). A sensor that resolves r_j cannot tell apart readings closer than
// r_j, so a basis block whose spread is round-off-sized carries no information about the
// direction of that spread. The paper's Eq. (4) nevertheless divides by it, and at a bit-exact or
// near-steady state a jam that moves the vehicle by 1e-7 ft gives a huge T^2. Adding the
// resolution's variance to the basis covariance, Sigma + diag(r_j^2), bounds every eigenvalue
// below by the resolution, so differences well under the resolution give a small T^2, at the
// price of longer delays (docs/design-notes.md#noise-in-the-basis-covariance).

#include <Eigen/Dense>

#include "detect/autoscale.h"
#include "detect/pca.h"

namespace subfdc::detect {

/// Column statistics of a basis block for the regularized covariance Sigma + diag(r_j^2): the
/// means and sample deviations of ComputeScaling, with
/// `scale(j) = max(sqrt(stddev(j)^2 + resolution(j)^2), std_floor(j))`, so that with no floor the
/// regularized covariance of the scaled block has unit diagonal (a correlation matrix). A column
/// of identical values has scale `max(resolution(j), std_floor(j))`; `zero_scale` is set only when
/// that is 0 too. Units: `resolution` and `std_floor` in the columns' units, >= 0.
/// Throws std::invalid_argument as ComputeScaling does, or when `resolution` has the wrong size
/// or a negative or non-finite entry.
Scaling ComputeRegularizedScaling(const Eigen::MatrixXd& basis_block,
                                  const Eigen::VectorXd& std_floor,
                                  const Eigen::VectorXd& resolution);

/// Eq. (2) for the regularized covariance: the principal components of
/// C_r = A^T A / (n_obsv - 1) + diag(d_j^2), where A is the scaled basis block and
/// d_j = `scaled_resolution(j)` = r_j / scale_j (dimensionless, >= 0). They come from the SVD
/// (Eigen::JacobiSVD) of the augmented (n_obsv + n_meas) x n_meas matrix
/// [A / sqrt(n_obsv - 1); diag(d)], whose Gram matrix is C_r: its singular values are the square
/// roots of C_r's eigenvalues (descending) and V holds the eigenvectors. `n_obsv` of the result
/// is the augmented row count, so NumericalRank applies numpy's matrix_rank rule to the augmented
/// matrix. With d = 0 the spectrum is that of DecomposeBlock (to round-off, not bit for bit).
/// Throws std::invalid_argument when `scaled_basis` has fewer than 2 rows or no columns, or
/// `scaled_resolution` has the wrong size or a negative or non-finite entry.
PcaModel DecomposeRegularizedBlock(const Eigen::MatrixXd& scaled_basis,
                                   const Eigen::VectorXd& scaled_resolution);

/// r_j / scale_j per column, the diagonal that DecomposeRegularizedBlock appends. Throws
/// std::invalid_argument on a size mismatch or when `scaling.zero_scale` is set.
Eigen::VectorXd ScaledResolution(const Eigen::VectorXd& resolution, const Scaling& scaling);

}  // namespace subfdc::detect
