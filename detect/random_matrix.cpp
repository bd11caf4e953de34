#include "detect/random_matrix.h"

namespace subfdc::detect {

Eigen::MatrixXd RandomNormalMatrix(Eigen::Index rows, Eigen::Index cols, Xoshiro256StarStar& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = StandardNormal(rng);
  }
  return m;
}

}  // namespace subfdc::detect
