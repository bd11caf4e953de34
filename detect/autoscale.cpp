#include "detect/autoscale.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::detect {

Scaling ComputeScaling(const Eigen::MatrixXd& basis_block, const Eigen::VectorXd& std_floor) {
  const Eigen::Index n = basis_block.rows();
  if (n < 2) {
    throw std::invalid_argument("ComputeScaling: basis block has " + std::to_string(n) +
                                " rows; a sample standard deviation needs at least 2");
  }
  if (std_floor.size() != basis_block.cols()) {
    throw std::invalid_argument("ComputeScaling: std_floor has " +
                                std::to_string(std_floor.size()) + " entries but the block has " +
                                std::to_string(basis_block.cols()) + " columns");
  }
  for (Eigen::Index j = 0; j < std_floor.size(); ++j) {
    if (!std::isfinite(std_floor(j)) || std_floor(j) < 0.0) {
      throw std::invalid_argument("ComputeScaling: std_floor[" + std::to_string(j) + "] = " +
                                  std::to_string(std_floor(j)) + " must be finite and >= 0");
    }
  }
  Scaling s;
  s.mean = basis_block.colwise().mean().transpose();
  // Two-pass formula: the centred sum of squares is exact to round-off even when the spread is
  // tiny compared with the mean (depth of 60 m varying by micrometres).
  s.stddev = ((basis_block.rowwise() - s.mean.transpose()).colwise().squaredNorm().transpose() /
              static_cast<double>(n - 1))
                 .cwiseSqrt();
  // A column of identical values has spread exactly 0, but its computed mean can differ from the
  // value by an ulp, leaving round-off residuals that a floor would then scale up. Pin both.
  for (Eigen::Index j = 0; j < basis_block.cols(); ++j) {
    if (basis_block.col(j).minCoeff() == basis_block.col(j).maxCoeff()) {
      s.mean(j) = basis_block(0, j);
      s.stddev(j) = 0.0;
    }
  }
  s.scale = s.stddev.cwiseMax(std_floor);
  s.zero_scale = (s.scale.array() == 0.0).any();
  return s;
}

Eigen::MatrixXd ApplyScaling(const Eigen::MatrixXd& block, const Scaling& scaling) {
  if (block.cols() != scaling.mean.size()) {
    throw std::invalid_argument("ApplyScaling: block has " + std::to_string(block.cols()) +
                                " columns but the scaling has " +
                                std::to_string(scaling.mean.size()));
  }
  if (scaling.zero_scale) {
    throw std::invalid_argument(
        "ApplyScaling: a column has zero standard deviation and a zero floor; the block cannot be "
        "autoscaled");
  }
  return (block.rowwise() - scaling.mean.transpose()).array().rowwise() /
         scaling.scale.transpose().array();
}

}  // namespace subfdc::detect
