// DesignDiscreteLqr against scipy (gain and closed-loop poles), the optimal cost it promises, and
// BrysonWeights against its definition.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/lqr.h"
#include "sim/riccati.h"
#include "tests/sim/scipy_reference.h"

namespace subfdc::sim {
namespace {

TEST(LqrTest, GainAndPolesMatchScipy) {
  for (const auto& system : testing::ScipyReference()) {
    SCOPED_TRACE(system.name);
    const LqrGain lqr = DesignDiscreteLqr(system.matrix("Ad"), system.matrix("Bd"),
                                          system.matrix("Q"), system.matrix("R"));
    EXPECT_LT(testing::RelativeError(lqr.K, system.matrix("K")), 1e-10);
    EXPECT_LT(testing::RelativeError(lqr.P, system.matrix("X_dare")), 1e-10);
    const Eigen::VectorXcd expected =
        system.matrix("poles_re").col(0).cast<std::complex<double>>() +
        std::complex<double>(0.0, 1.0) *
            system.matrix("poles_im").col(0).cast<std::complex<double>>();
    ASSERT_EQ(lqr.closed_loop_eigenvalues.size(), expected.size());
    // Each reference pole must have a computed pole next to it (the orders may differ).
    for (Eigen::Index i = 0; i < expected.size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < expected.size(); ++j) {
        nearest = std::min(nearest, std::abs(lqr.closed_loop_eigenvalues(j) - expected(i)));
      }
      EXPECT_LT(nearest, 1e-10) << "pole " << expected(i);
      EXPECT_LT(std::abs(lqr.closed_loop_eigenvalues(i)), 1.0);
    }
  }
}

// The LQR's promise: from x0 under u = -K x, sum_k x'Qx + u'Ru = x0' P x0.
TEST(LqrTest, ClosedLoopCostEqualsRiccatiCostToGo) {
  for (const auto& system : testing::ScipyReference()) {
    SCOPED_TRACE(system.name);
    const Eigen::MatrixXd& Ad = system.matrix("Ad");
    const Eigen::MatrixXd& Bd = system.matrix("Bd");
    const Eigen::MatrixXd& Q = system.matrix("Q");
    const Eigen::MatrixXd& R = system.matrix("R");
    const LqrGain lqr = DesignDiscreteLqr(Ad, Bd, Q, R);
    ASSERT_LT(lqr.closed_loop_eigenvalues.cwiseAbs().maxCoeff(), 0.95);
    const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(Ad.rows(), 1.0, -0.5);
    Eigen::VectorXd x = x0;
    double cost = 0.0;
    // The slowest pole has |z| < 0.95 here, so 2000 samples leave < 1e-40 of the cost out.
    for (int k = 0; k < 2000; ++k) {
      const Eigen::VectorXd u = -lqr.K * x;
      cost += x.dot(Q * x) + u.dot(R * u);
      x = Ad * x + Bd * u;
    }
    const double promised = x0.dot(lqr.P * x0);
    EXPECT_NEAR(cost, promised, 1e-10 * promised);
  }
}

TEST(LqrTest, UnstabilizableDesignThrows) {
  const Eigen::MatrixXd Ad = Eigen::Vector2d(1.2, 0.5).asDiagonal();
  const Eigen::MatrixXd Bd = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  EXPECT_THROW(
      DesignDiscreteLqr(Ad, Bd, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)),
      RiccatiError);
}

TEST(BrysonWeightsTest, InverseSquaresOnTheDiagonalAndZeroForInfinity) {
  const double inf = std::numeric_limits<double>::infinity();
  const LqrWeights w = BrysonWeights(Eigen::Vector3d(2.0, inf, 0.1), Eigen::Vector2d(0.5, 4.0));
  ASSERT_EQ(w.Q.rows(), 3);
  ASSERT_EQ(w.Q.cols(), 3);
  ASSERT_EQ(w.R.rows(), 2);
  ASSERT_EQ(w.R.cols(), 2);
  EXPECT_DOUBLE_EQ(w.Q(0, 0), 0.25);
  EXPECT_EQ(w.Q(1, 1), 0.0);
  EXPECT_DOUBLE_EQ(w.Q(2, 2), 100.0);
  EXPECT_DOUBLE_EQ(w.R(0, 0), 4.0);
  EXPECT_DOUBLE_EQ(w.R(1, 1), 1.0 / 16.0);
  EXPECT_EQ((w.Q - Eigen::MatrixXd(w.Q.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((w.R - Eigen::MatrixXd(w.R.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
}

TEST(BrysonWeightsTest, BadMaximaAreRejected) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd ok = Eigen::Vector2d(1.0, 1.0);
  EXPECT_THROW(BrysonWeights(Eigen::Vector2d(0.0, 1.0), ok), std::invalid_argument);
  EXPECT_THROW(BrysonWeights(Eigen::Vector2d(-1.0, 1.0), ok), std::invalid_argument);
  EXPECT_THROW(BrysonWeights(Eigen::Vector2d(nan, 1.0), ok), std::invalid_argument);
  EXPECT_THROW(BrysonWeights(Eigen::Vector2d(1e-200, 1.0), ok), std::invalid_argument);
  EXPECT_THROW(BrysonWeights(ok, Eigen::Vector2d(1.0, inf)), std::invalid_argument);
  EXPECT_THROW(BrysonWeights(ok, Eigen::Vector2d(1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(BrysonWeights(Eigen::VectorXd(), ok), std::invalid_argument);
  try {
    BrysonWeights(ok, Eigen::Vector2d(1.0, -2.0));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_inputs(1) = -2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace subfdc::sim
