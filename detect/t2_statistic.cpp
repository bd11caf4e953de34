#include "detect/t2_statistic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::detect {

Eigen::VectorXd RowT2(const Eigen::MatrixXd& scaled_new_block, const RetainedComponents& pca) {
  if (scaled_new_block.cols() != pca.p.rows()) {
    throw std::invalid_argument("RowT2: block has " + std::to_string(scaled_new_block.cols()) +
                                " columns but P has " + std::to_string(pca.p.rows()) + " rows");
  }
  if (!(pca.sigma.array() > 0.0).all()) {
    throw std::invalid_argument("RowT2: every retained singular value must be > 0");
  }
  // z_i = P^T x_i for all rows at once, then scale each coordinate by 1 / sigma_k.
  const Eigen::MatrixXd z =
      (scaled_new_block * pca.p).array().rowwise() / pca.sigma.transpose().array();
  return z.rowwise().squaredNorm();
}

double SummaryT2(const Eigen::VectorXd& row_t2) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < row_t2.size(); ++i)
    sum += std::log(std::max(row_t2(i), kRowT2Floor));
  return sum;
}

}  // namespace subfdc::detect
