// DiscretizeZeroOrderHold against scipy.signal.cont2discrete and closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/zero_order_hold.h"
#include "tests/sim/scipy_reference.h"

namespace subfdc::sim {
namespace {

TEST(ZeroOrderHoldTest, MatchesScipyCont2Discrete) {
  for (const auto& system : testing::ScipyReference()) {
    SCOPED_TRACE(system.name);
    const DiscreteStateSpace d =
        DiscretizeZeroOrderHold(system.matrix("A"), system.matrix("B"), system.scalar("dt_s"));
    EXPECT_LT(testing::RelativeError(d.A, system.matrix("Ad")), 1e-12);
    EXPECT_LT(testing::RelativeError(d.B, system.matrix("Bd")), 1e-12);
    EXPECT_EQ(d.dt_s, system.scalar("dt_s"));
  }
}

// xdot = a x + b u: Ad = e^{a dt}, Bd = (e^{a dt} - 1) b / a.
TEST(ZeroOrderHoldTest, ScalarMatchesClosedForm) {
  const double a = -0.7, b = 2.0, dt = 0.125;
  const DiscreteStateSpace d = DiscretizeZeroOrderHold(Eigen::MatrixXd::Constant(1, 1, a),
                                                       Eigen::MatrixXd::Constant(1, 1, b), dt);
  EXPECT_NEAR(d.A(0, 0), std::exp(a * dt), 1e-15);
  EXPECT_NEAR(d.B(0, 0), std::expm1(a * dt) * b / a, 1e-15);
}

// The double integrator (singular A): Ad = [[1, dt], [0, 1]], Bd = [dt^2 / 2, dt].
TEST(ZeroOrderHoldTest, DoubleIntegratorMatchesClosedForm) {
  const double dt = 0.3;
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0.0, 1.0, 0.0, 0.0).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  const DiscreteStateSpace d = DiscretizeZeroOrderHold(A, B, dt);
  EXPECT_NEAR(d.A(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(d.A(0, 1), dt, 1e-15);
  EXPECT_NEAR(d.A(1, 0), 0.0, 1e-15);
  EXPECT_NEAR(d.A(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(d.B(0, 0), dt * dt / 2.0, 1e-15);
  EXPECT_NEAR(d.B(1, 0), dt, 1e-15);
}

TEST(ZeroOrderHoldTest, BadInputIsRejected) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THROW(DiscretizeZeroOrderHold(Eigen::MatrixXd::Ones(2, 3), B, 0.1), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(A, Eigen::MatrixXd::Ones(3, 1), 0.1), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(A, B, 0.0), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(A, B, -0.1), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(A, B, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  Eigen::MatrixXd bad = A;
  bad(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(DiscretizeZeroOrderHold(bad, B, 0.1), std::invalid_argument);
  try {
    DiscretizeZeroOrderHold(A, B, -0.1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt_s = -0.1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace subfdc::sim
