#include "detect/pca.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace subfdc::detect {

PcaModel DecomposeBlock(const Eigen::MatrixXd& scaled_basis) {
  if (scaled_basis.rows() < 2 || scaled_basis.cols() < 1) {
    throw std::invalid_argument("DecomposeBlock: block is " + std::to_string(scaled_basis.rows()) +
                                " x " + std::to_string(scaled_basis.cols()) +
                                "; it needs at least 2 rows and 1 column");
  }
  const double inv_sqrt = 1.0 / std::sqrt(static_cast<double>(scaled_basis.rows() - 1));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled_basis * inv_sqrt, Eigen::ComputeFullV);
  PcaModel model;
  model.singular_values = svd.singularValues();
  model.v = svd.matrixV();
  model.n_obsv = scaled_basis.rows();
  return model;
}

RetainedComponents SelectComponents(const PcaModel& model, int n_var) {
  if (n_var < 1 || n_var > model.singular_values.size()) {
    throw std::invalid_argument("SelectComponents: n_var = " + std::to_string(n_var) +
                                " must be in [1, " + std::to_string(model.singular_values.size()) +
                                "]");
  }
  return {model.singular_values.head(n_var), model.v.leftCols(n_var)};
}

int NumericalRank(const PcaModel& model) {
  if (model.singular_values.size() == 0) return 0;
  const double sigma_max = model.singular_values(0);
  const double dims =
      static_cast<double>(std::max<Eigen::Index>(model.n_obsv, model.singular_values.size()));
  const double tol = dims * std::numeric_limits<double>::epsilon() * sigma_max;
  return static_cast<int>((model.singular_values.array() > tol).count());
}

}  // namespace subfdc::detect
