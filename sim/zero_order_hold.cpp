#include "sim/zero_order_hold.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace subfdc::sim {

DiscreteStateSpace DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                           double dt_s) {
  if (A.rows() == 0 || A.rows() != A.cols()) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: A is " + std::to_string(A.rows()) + "x" +
                                std::to_string(A.cols()) + ", must be square and non-empty");
  }
  if (B.rows() != A.rows()) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: B has " + std::to_string(B.rows()) +
                                " rows, must have " + std::to_string(A.rows()) + " (as A)");
  }
  if (!A.allFinite()) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: A has a non-finite entry");
  }
  if (!B.allFinite()) {
    throw std::invalid_argument("DiscretizeZeroOrderHold: B has a non-finite entry");
  }
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) {
    std::ostringstream out;
    out << "DiscretizeZeroOrderHold: dt_s = " << dt_s << ", must be finite and positive";
    throw std::invalid_argument(out.str());
  }
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * dt_s;
  augmented.topRightCorner(n, m) = B * dt_s;
  const Eigen::MatrixXd transition = augmented.exp();
  if (!transition.allFinite()) {
    std::ostringstream out;
    out << "DiscretizeZeroOrderHold: exp([[A, B], [0, 0]] dt) overflowed for dt_s = " << dt_s;
    throw std::invalid_argument(out.str());
  }
  return DiscreteStateSpace{transition.topLeftCorner(n, n), transition.topRightCorner(n, m), dt_s};
}

}  // namespace subfdc::sim
