#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace subfdc::detect {

/// Reference singular values of "pure noise" for the Parallel Analysis Method (paper Section 2.C):
/// `num_random_matrices` matrices of n_obsv x n_meas independent standard normal numbers (from
/// Xoshiro256StarStar seeded with `seed`, one stream for all matrices), each autoscaled like A
/// (its own column means and sample deviations) and decomposed as in Eq. (2); the result is the
/// element-wise mean of their singular values, in descending order.
///
/// The noise values depend only on the block shape and the seed, never on the data, so a detector
/// computes them once and reuses them for every block. Throws std::invalid_argument unless
/// n_obsv >= 2, n_meas >= 1 and num_random_matrices >= 1.
Eigen::VectorXd NoiseSingularValues(int n_obsv, int n_meas, int num_random_matrices,
                                    std::uint64_t seed);

/// n_var by parallel analysis: the number of *leading* singular values of A that exceed the noise
/// singular value of the same rank (the count stops at the first one that does not, since only the
/// n_var largest can be retained). When none exceeds, returns 1: the largest component is always
/// kept, as the paper's results always retain at least one. Throws std::invalid_argument when the
/// two vectors differ in size or are empty.
int ParallelAnalysisComponentCount(const Eigen::VectorXd& singular_values,
                                   const Eigen::VectorXd& noise_singular_values);

/// Convenience: NoiseSingularValues(n_obsv, singular_values.size(), ...) then the count above.
int ParallelAnalysisComponentCount(const Eigen::VectorXd& singular_values, int n_obsv,
                                   int num_random_matrices, std::uint64_t seed);

}  // namespace subfdc::detect
