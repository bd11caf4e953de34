#include "detect/parallel_analysis.h"

#include <stdexcept>
#include <string>

#include "detect/autoscale.h"
#include "detect/pca.h"
#include "detect/random_matrix.h"

namespace subfdc::detect {

Eigen::VectorXd NoiseSingularValues(int n_obsv, int n_meas, int num_random_matrices,
                                    std::uint64_t seed) {
  if (n_obsv < 2 || n_meas < 1 || num_random_matrices < 1) {
    throw std::invalid_argument("NoiseSingularValues: n_obsv = " + std::to_string(n_obsv) +
                                ", n_meas = " + std::to_string(n_meas) +
                                ", num_random_matrices = " + std::to_string(num_random_matrices) +
                                "; need n_obsv >= 2, n_meas >= 1, num_random_matrices >= 1");
  }
  Xoshiro256StarStar rng(seed);
  const Eigen::VectorXd no_floor = Eigen::VectorXd::Zero(n_meas);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n_meas);
  for (int m = 0; m < num_random_matrices; ++m) {
    const Eigen::MatrixXd b = RandomNormalMatrix(n_obsv, n_meas, rng);
    const Scaling scaling = ComputeScaling(b, no_floor);
    // Continuous draws make a zero-spread column a probability-zero event; name it if it happens.
    if (scaling.zero_scale) {
      throw std::runtime_error("NoiseSingularValues: a random column has zero spread (seed " +
                               std::to_string(seed) + ")");
    }
    sum += DecomposeBlock(ApplyScaling(b, scaling)).singular_values;
  }
  return sum / static_cast<double>(num_random_matrices);
}

int ParallelAnalysisComponentCount(const Eigen::VectorXd& singular_values,
                                   const Eigen::VectorXd& noise_singular_values) {
  if (singular_values.size() == 0 || singular_values.size() != noise_singular_values.size()) {
    throw std::invalid_argument(
        "ParallelAnalysisComponentCount: " + std::to_string(singular_values.size()) +
        " singular values against " + std::to_string(noise_singular_values.size()) +
        " noise values; they must be equal in number and non-empty");
  }
  int count = 0;
  while (count < singular_values.size() && singular_values(count) > noise_singular_values(count)) {
    ++count;
  }
  return count == 0 ? 1 : count;
}

int ParallelAnalysisComponentCount(const Eigen::VectorXd& singular_values, int n_obsv,
                                   int num_random_matrices, std::uint64_t seed) {
  return ParallelAnalysisComponentCount(
      singular_values, NoiseSingularValues(n_obsv, static_cast<int>(singular_values.size()),
                                           num_random_matrices, seed));
}

}  // namespace subfdc::detect
