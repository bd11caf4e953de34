#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "detect/autoscale.h"
#include "detect/parallel_analysis.h"
#include "detect/pca.h"
#include "detect/random_matrix.h"

namespace subfdc::detect {
namespace {

Eigen::VectorXd SingularValuesOf(const Eigen::MatrixXd& a) {
  return DecomposeBlock(ApplyScaling(a, ComputeScaling(a, Eigen::VectorXd::Zero(a.cols()))))
      .singular_values;
}

// n_obsv x n_meas data: `rank` smooth latent signals mixed into every column, plus small
// independent noise (from the same generator, another seed).
Eigen::MatrixXd KnownRank(int n_obsv, int n_meas, int rank, double noise, std::uint64_t seed) {
  Xoshiro256StarStar rng(seed);
  Eigen::MatrixXd latent(n_obsv, rank), mix(rank, n_meas);
  for (int i = 0; i < n_obsv; ++i) {
    for (int k = 0; k < rank; ++k) latent(i, k) = std::sin((k + 1) * 0.37 * i + k);
  }
  for (int k = 0; k < rank; ++k) {
    for (int j = 0; j < n_meas; ++j) mix(k, j) = 1.0 + std::cos(1.7 * j + 2.3 * k) * (k + 1);
  }
  return latent * mix + noise * RandomNormalMatrix(n_obsv, n_meas, rng);
}

// Two generators with one seed agree bit for bit; another seed gives another stream.
TEST(RandomMatrix, DeterministicAndStandardNormal) {
  Xoshiro256StarStar a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.Next();
    EXPECT_EQ(x, b.Next());
    EXPECT_NE(x, c.Next());
  }
  // Sample moments of 200,000 draws: mean within 5 standard errors of 0 (se = 1/sqrt(n)), variance
  // within 5 standard errors of 1 (se = sqrt(2/n)).
  Xoshiro256StarStar rng(7);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = StandardNormal(rng);
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum_sq += z * z;
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));
  EXPECT_LT(std::abs(var - 1.0), 5.0 * std::sqrt(2.0 / n));
}

TEST(ParallelAnalysis, NoiseValuesDeterministicAndAutoscaled) {
  const Eigen::VectorXd a = NoiseSingularValues(17, 4, 20, 1);
  EXPECT_EQ(a, NoiseSingularValues(17, 4, 20, 1));  // Bit for bit.
  EXPECT_NE(a, NoiseSingularValues(17, 4, 20, 2));
  // Each autoscaled matrix has sum sigma_k^2 = trace(correlation) = n_meas; one matrix shows it.
  EXPECT_NEAR(NoiseSingularValues(17, 4, 1, 5).squaredNorm(), 4.0, 1e-12);
  for (int k = 1; k < 4; ++k) EXPECT_GE(a(k - 1), a(k));
  EXPECT_THROW(NoiseSingularValues(1, 4, 20, 1), std::invalid_argument);
  EXPECT_THROW(NoiseSingularValues(17, 0, 20, 1), std::invalid_argument);
  EXPECT_THROW(NoiseSingularValues(17, 4, 0, 1), std::invalid_argument);
}

TEST(ParallelAnalysis, FindsKnownRank) {
  for (int rank = 1; rank <= 3; ++rank) {
    const Eigen::MatrixXd a = KnownRank(40, 6, rank, 0.01, 100 + rank);
    EXPECT_EQ(ParallelAnalysisComponentCount(SingularValuesOf(a), 40, 20, 1), rank) << rank;
  }
}

TEST(ParallelAnalysis, CountsLeadingValuesOnlyAndKeepsAtLeastOne) {
  const Eigen::Vector3d noise(1.5, 0.9, 0.1);
  EXPECT_EQ(ParallelAnalysisComponentCount(Eigen::Vector3d(2.5, 0.3, 0.2), noise), 1);
  EXPECT_EQ(ParallelAnalysisComponentCount(Eigen::Vector3d(1.6, 1.0, 0.11), noise), 3);
  EXPECT_EQ(ParallelAnalysisComponentCount(Eigen::Vector3d(1.4, 1.0, 0.2), noise), 1);  // None.
  EXPECT_EQ(ParallelAnalysisComponentCount(Eigen::Vector3d(1.5, 1.0, 0.2), noise), 1);  // Equal.
  EXPECT_THROW(ParallelAnalysisComponentCount(Eigen::Vector2d(1, 1), noise), std::invalid_argument);
  EXPECT_THROW(ParallelAnalysisComponentCount(Eigen::VectorXd(), Eigen::VectorXd()),
               std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::detect
