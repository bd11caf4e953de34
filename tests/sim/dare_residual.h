#pragma once
// The relative residuals of a discrete Riccati solution and of its gain, for the autopilot tests.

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

/// ||K - (R + B'PB)^-1 B'PA|| / ||(R + B'PB)^-1 B'PA||: whether the gain is the one the Riccati
/// solution implies.
inline double GainResidual(const DiscreteStateSpace& plant, const LqrGain& lqr,
                           const Eigen::MatrixXd& r) {
  const Eigen::MatrixXd& p = lqr.P;
  const Eigen::MatrixXd k =
      (r + plant.B.transpose() * p * plant.B).ldlt().solve(plant.B.transpose() * p * plant.A);
  return (k - lqr.K).norm() / k.norm();
}

}  // namespace subfdc::sim::testing
