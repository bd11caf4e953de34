#include "detect/resolution_regularization.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::detect {
namespace {

void CheckNonNegative(const char* function, const char* name, const Eigen::VectorXd& v,
                      Eigen::Index expected_size) {
  if (v.size() != expected_size) {
    throw std::invalid_argument(std::string(function) + ": " + name + " has " +
                                std::to_string(v.size()) + " entries but the block has " +
                                std::to_string(expected_size) + " columns");
  }
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v(j)) || v(j) < 0.0) {
      throw std::invalid_argument(std::string(function) + ": " + name + "[" + std::to_string(j) +
                                  "] = " + std::to_string(v(j)) + " must be finite and >= 0");
    }
  }
}

}  // namespace

Scaling ComputeRegularizedScaling(const Eigen::MatrixXd& basis_block,
                                  const Eigen::VectorXd& std_floor,
                                  const Eigen::VectorXd& resolution) {
  CheckNonNegative("ComputeRegularizedScaling", "resolution", resolution, basis_block.cols());
  // Means, deviations and the floor's checks exactly as for the paper's autoscaling.
  Scaling s = ComputeScaling(basis_block, std_floor);
  s.scale =
      (s.stddev.array().square() + resolution.array().square()).sqrt().matrix().cwiseMax(std_floor);
  s.zero_scale = (s.scale.array() == 0.0).any();
  return s;
}

Eigen::VectorXd ScaledResolution(const Eigen::VectorXd& resolution, const Scaling& scaling) {
  CheckNonNegative("ScaledResolution", "resolution", resolution, scaling.scale.size());
  if (scaling.zero_scale) {
    throw std::invalid_argument(
        "ScaledResolution: a column has zero scale; resolution / scale is undefined");
  }
  return resolution.cwiseQuotient(scaling.scale);
}

PcaModel DecomposeRegularizedBlock(const Eigen::MatrixXd& scaled_basis,
                                   const Eigen::VectorXd& scaled_resolution) {
  const Eigen::Index n = scaled_basis.rows(), m = scaled_basis.cols();
  if (n < 2 || m < 1) {
    throw std::invalid_argument("DecomposeRegularizedBlock: block is " + std::to_string(n) + " x " +
                                std::to_string(m) + "; it needs at least 2 rows and 1 column");
  }
  CheckNonNegative("DecomposeRegularizedBlock", "scaled_resolution", scaled_resolution, m);
  // The Gram matrix of the stacked matrix is the regularized covariance, so its SVD gives the
  // eigen-decomposition without ever forming A^T A (which would square the condition number).
  Eigen::MatrixXd augmented(n + m, m);
  augmented.topRows(n) = scaled_basis * (1.0 / std::sqrt(static_cast<double>(n - 1)));
  augmented.bottomRows(m) = scaled_resolution.asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(augmented, Eigen::ComputeFullV);
  PcaModel model;
  model.singular_values = svd.singularValues();
  model.v = svd.matrixV();
  model.n_obsv = n + m;
  return model;
}

}  // namespace subfdc::detect
