#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "detect/autoscale.h"
#include "detect/pca.h"

namespace subfdc::detect {
namespace {

// Column 0 = 1,2,3,4: mean 2.5, sample variance 5/3. Column 1 = 10,10,10,14: mean 11, variance 4.
TEST(Autoscale, MeansAndSampleDeviationsByHand) {
  Eigen::MatrixXd a(4, 2);
  a << 1, 10, 2, 10, 3, 10, 4, 14;
  const Scaling s = ComputeScaling(a, Eigen::VectorXd::Zero(2));
  EXPECT_DOUBLE_EQ(s.mean(0), 2.5);
  EXPECT_DOUBLE_EQ(s.mean(1), 11.0);
  EXPECT_NEAR(s.stddev(0), std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(s.stddev(1), 2.0, 1e-15);
  EXPECT_FALSE(s.zero_scale);
  const Eigen::MatrixXd x = ApplyScaling(a, s);
  EXPECT_NEAR(x(0, 0), -1.5 / std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(x(3, 1), 1.5, 1e-15);
  // Autoscaled columns: zero mean, unit sample variance.
  EXPECT_NEAR(x.colwise().sum().norm(), 0.0, 1e-14);
  EXPECT_NEAR(x.col(0).squaredNorm() / 3.0, 1.0, 1e-14);
}

TEST(Autoscale, FloorReplacesSmallDeviationsAndZeroIsFlagged) {
  Eigen::MatrixXd a(3, 2);
  a << 5, 1, 5, 2, 5, 3;
  const Scaling no_floor = ComputeScaling(a, Eigen::VectorXd::Zero(2));
  EXPECT_TRUE(no_floor.zero_scale);
  EXPECT_THROW(ApplyScaling(a, no_floor), std::invalid_argument);

  const Scaling floored = ComputeScaling(a, Eigen::Vector2d(0.01, 10.0));
  EXPECT_FALSE(floored.zero_scale);
  EXPECT_DOUBLE_EQ(floored.scale(0), 0.01);
  EXPECT_DOUBLE_EQ(floored.scale(1), 10.0);  // Floor above the spread of 1 wins.
  EXPECT_DOUBLE_EQ(floored.stddev(1), 1.0);
  const Eigen::MatrixXd x = ApplyScaling(a, floored);
  EXPECT_TRUE(x.allFinite());
  EXPECT_DOUBLE_EQ(x(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(x(2, 1), 0.1);
}

TEST(Autoscale, RejectsBadInput) {
  EXPECT_THROW(ComputeScaling(Eigen::MatrixXd::Ones(1, 2), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
  EXPECT_THROW(ComputeScaling(Eigen::MatrixXd::Ones(3, 2), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  EXPECT_THROW(ComputeScaling(Eigen::MatrixXd::Ones(3, 2), Eigen::Vector2d(0.0, -1.0)),
               std::invalid_argument);
  EXPECT_THROW(ApplyScaling(Eigen::MatrixXd::Ones(3, 3),
                            ComputeScaling(Eigen::MatrixXd::Random(3, 2), Eigen::Vector2d::Zero())),
               std::invalid_argument);
}

// Two autoscaled columns with sample correlation r: the correlation matrix [[1, r], [r, 1]] has
// eigenvalues 1 + r and 1 - r, so Eq. (2) gives singular values sqrt(1 + r) and sqrt(1 - r) with
// eigenvectors (1, 1)/sqrt(2) and (1, -1)/sqrt(2).
TEST(Pca, TwoColumnClosedForm) {
  Eigen::MatrixXd a(6, 2);
  a << 1, 2, 2, 1, 3, 5, 4, 3, 5, 6, 6, 4;
  const Scaling s = ComputeScaling(a, Eigen::VectorXd::Zero(2));
  const Eigen::MatrixXd x = ApplyScaling(a, s);
  const double r = x.col(0).dot(x.col(1)) / 5.0;
  const PcaModel m = DecomposeBlock(x);
  ASSERT_EQ(m.singular_values.size(), 2);
  EXPECT_NEAR(m.singular_values(0), std::sqrt(1 + r), 1e-14);
  EXPECT_NEAR(m.singular_values(1), std::sqrt(1 - r), 1e-14);
  EXPECT_NEAR(std::abs(m.v(0, 0)), 1 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(m.v(0, 0) * m.v(1, 0), 0.5, 1e-14);   // Same sign: (1, 1) direction.
  EXPECT_NEAR(m.v(0, 1) * m.v(1, 1), -0.5, 1e-14);  // Opposite: (1, -1).
  EXPECT_EQ(NumericalRank(m), 2);

  const RetainedComponents one = SelectComponents(m, 1);
  EXPECT_EQ(one.sigma.size(), 1);
  EXPECT_EQ(one.p.rows(), 2);
  EXPECT_EQ(one.p.cols(), 1);
  EXPECT_THROW(SelectComponents(m, 0), std::invalid_argument);
  EXPECT_THROW(SelectComponents(m, 3), std::invalid_argument);
}

// Squared singular values are the eigenvalues of the covariance A^T A / (n - 1) (checked with an
// eigensolver, a different algorithm), and V diagonalizes it.
TEST(Pca, SingularValuesAreCovarianceEigenvalues) {
  Eigen::MatrixXd a(20, 4);
  for (int i = 0; i < 20; ++i) {
    const double t = 0.3 * i;
    a.row(i) << std::sin(t), std::cos(1.3 * t), t * t, std::sin(t) + 0.1 * std::cos(5 * t);
  }
  const Eigen::MatrixXd x = ApplyScaling(a, ComputeScaling(a, Eigen::VectorXd::Zero(4)));
  const PcaModel m = DecomposeBlock(x);
  const Eigen::MatrixXd cov = x.transpose() * x / 19.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::VectorXd desc = eig.eigenvalues().reverse();
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(m.singular_values(k) * m.singular_values(k), desc(k), 1e-12);
  const Eigen::MatrixXd d = m.v.transpose() * cov * m.v;
  EXPECT_NEAR((d - Eigen::MatrixXd(d.diagonal().asDiagonal())).norm(), 0.0, 1e-12);
}

TEST(Pca, NumericalRankOfDegenerateBlocks) {
  Eigen::MatrixXd a(10, 3);
  for (int i = 0; i < 10; ++i) a.row(i) << i, 2.0 * i, -3.0 * i + 1.0;  // Rank 1 after centring.
  const Eigen::MatrixXd x = ApplyScaling(a, ComputeScaling(a, Eigen::VectorXd::Zero(3)));
  EXPECT_EQ(NumericalRank(DecomposeBlock(x)), 1);
  EXPECT_EQ(NumericalRank(DecomposeBlock(Eigen::MatrixXd::Zero(10, 3))), 0);
}

}  // namespace
}  // namespace subfdc::detect
