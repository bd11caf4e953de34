#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "detect/autoscale.h"
#include "detect/pca.h"
#include "detect/t2_statistic.h"

namespace subfdc::detect {
namespace {

// Eq. (4) by hand: P = I, Sigma = diag(2, 0.5): T² = (x1/2)^2 + (x2/0.5)^2.
TEST(RowT2, DiagonalByHand) {
  RetainedComponents pca{Eigen::Vector2d(2.0, 0.5), Eigen::Matrix2d::Identity()};
  Eigen::MatrixXd x(3, 2);
  x << 1, 1, 2, 0, 0, -0.25;
  const Eigen::VectorXd t2 = RowT2(x, pca);
  EXPECT_DOUBLE_EQ(t2(0), 0.25 + 4.0);
  EXPECT_DOUBLE_EQ(t2(1), 1.0);
  EXPECT_DOUBLE_EQ(t2(2), 0.25);
}

// A rotated P with one retained component: T² = (p^T x)^2 / sigma^2.
TEST(RowT2, OneRotatedComponentByHand) {
  Eigen::MatrixXd p(2, 1);
  p << 0.6, 0.8;
  RetainedComponents pca{Eigen::VectorXd::Constant(1, 1.5), p};
  Eigen::MatrixXd x(2, 2);
  x << 1, 2, 4, -3;  // p^T x = 2.2 and 0.
  const Eigen::VectorXd t2 = RowT2(x, pca);
  EXPECT_NEAR(t2(0), 2.2 * 2.2 / 2.25, 1e-15);
  EXPECT_NEAR(t2(1), 0.0, 1e-15);
}

// With every component retained, Eq. (4) is the Mahalanobis distance x^T C^-1 x for the basis
// correlation matrix C (an identity of the SVD; C is inverted here by LU, not by the SVD).
TEST(RowT2, FullRankEqualsMahalanobisDistance) {
  Eigen::MatrixXd basis(17, 3), next(17, 3);
  for (int i = 0; i < 17; ++i) {
    const double t = 0.2 * i;
    basis.row(i) << std::sin(t), std::cos(0.7 * t) + 0.2 * t, t + 0.05 * std::sin(9 * t);
    next.row(i) << std::sin(t) + 0.1, std::cos(0.7 * t) + 0.3 * t, t;
  }
  const Scaling s = ComputeScaling(basis, Eigen::VectorXd::Zero(3));
  const Eigen::MatrixXd xb = ApplyScaling(basis, s), xn = ApplyScaling(next, s);
  const Eigen::MatrixXd c_inv = (xb.transpose() * xb / 16.0).inverse();
  const Eigen::VectorXd t2 = RowT2(xn, SelectComponents(DecomposeBlock(xb), 3));
  for (int i = 0; i < 17; ++i) {
    const double expected = xn.row(i) * c_inv * xn.row(i).transpose();
    EXPECT_NEAR(t2(i), expected, 1e-9 * expected) << i;
  }
}

// On its own basis block, sum_i T²_i = (n_obsv - 1) n_var exactly: sum_i x_i^T P S^-2 P^T x_i
// = trace(S^-2 P^T A^T A P) = (n - 1) trace(I_nvar).
TEST(RowT2, InSampleSumIsDegreesOfFreedom) {
  Eigen::MatrixXd basis(12, 4);
  for (int i = 0; i < 12; ++i) {
    const double t = 0.4 * i;
    basis.row(i) << t, std::sin(t), std::cos(2 * t), std::exp(-t);
  }
  const Eigen::MatrixXd x = ApplyScaling(basis, ComputeScaling(basis, Eigen::VectorXd::Zero(4)));
  const PcaModel m = DecomposeBlock(x);
  for (int n_var = 1; n_var <= 4; ++n_var) {
    EXPECT_NEAR(RowT2(x, SelectComponents(m, n_var)).sum(), 11.0 * n_var, 1e-10) << n_var;
  }
}

TEST(RowT2, RejectsShapeMismatchAndZeroSigma) {
  RetainedComponents pca{Eigen::Vector2d(1.0, 0.0), Eigen::Matrix2d::Identity()};
  EXPECT_THROW(RowT2(Eigen::MatrixXd::Ones(3, 2), pca), std::invalid_argument);
  pca.sigma << 1.0, 1.0;
  EXPECT_THROW(RowT2(Eigen::MatrixXd::Ones(3, 3), pca), std::invalid_argument);
}

// Eq. (5) by hand, and the documented floor for T²_i = 0.
TEST(SummaryT2, SumOfLogsAndZeroFloor) {
  EXPECT_NEAR(SummaryT2(Eigen::Vector3d(1.0, std::exp(2.0), std::exp(-0.5))), 1.5, 1e-15);
  const double with_zero = SummaryT2(Eigen::Vector3d(0.0, 1.0, std::exp(1.0)));
  EXPECT_TRUE(std::isfinite(with_zero));
  EXPECT_DOUBLE_EQ(with_zero, std::log(std::numeric_limits<double>::min()) + 1.0);
  EXPECT_DOUBLE_EQ(SummaryT2(Eigen::VectorXd::Zero(17)),
                   17.0 * std::log(std::numeric_limits<double>::min()));
}

}  // namespace
}  // namespace subfdc::detect
