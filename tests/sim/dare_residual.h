#pragma once
// The relative residual of a discrete Riccati solution, for the autopilot tests.

#include <Eigen/Dense>

#include "sim/lqr.h"
#include "sim/zero_order_hold.h"

namespace subfdc::sim::testing {

/// ||P - (A'PA - A'PB (R + B'PB)^-1 B'PA + Q)|| / ||P|| for the LQR solved on `plant`.
inline double DareResidual(const DiscreteStateSpace& plant, const LqrGain& lqr,
                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const auto& a = plant.A;
  const auto& b = plant.B;
  const auto& p = lqr.P;
  const Eigen::MatrixXd rhs =
      a.transpose() * p * a -
      a.transpose() * p * b * (r + b.transpose() * p * b).inverse() * b.transpose() * p * a + q;
  return (p - rhs).norm() / p.norm();
}

}  // namespace subfdc::sim::testing
