#include "sim/lqr.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/riccati.h"

namespace subfdc::sim {

LqrGain DesignDiscreteLqr(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  LqrGain design;
  design.P = SolveDiscreteAlgebraicRiccati(Ad, Bd, Q, R);
  const Eigen::MatrixXd btp = Bd.transpose() * design.P;
  design.K = (R + btp * Bd).ldlt().solve(btp * Ad);
  design.closed_loop_eigenvalues = (Ad - Bd * design.K).eigenvalues();
  return design;
}

LqrWeights BrysonWeights(const Eigen::VectorXd& max_state_errors,
                         const Eigen::VectorXd& max_inputs) {
  if (max_state_errors.size() == 0 || max_inputs.size() == 0) {
    throw std::invalid_argument("BrysonWeights: max_state_errors and max_inputs must be non-empty");
  }
  LqrWeights weights{Eigen::MatrixXd::Zero(max_state_errors.size(), max_state_errors.size()),
                     Eigen::MatrixXd::Zero(max_inputs.size(), max_inputs.size())};
  for (Eigen::Index i = 0; i < max_state_errors.size(); ++i) {
    const double e = max_state_errors(i);
    if (!(e > 0.0)) {
      std::ostringstream out;
      out << "BrysonWeights: max_state_errors(" << i << ") = " << e
          << ", must be positive (+inf for no weight)";
      throw std::invalid_argument(out.str());
    }
    weights.Q(i, i) = std::isinf(e) ? 0.0 : 1.0 / (e * e);
    if (!std::isfinite(weights.Q(i, i))) {
      std::ostringstream out;
      out << "BrysonWeights: max_state_errors(" << i << ") = " << e
          << " is so small that 1/e^2 overflows";
      throw std::invalid_argument(out.str());
    }
  }
  for (Eigen::Index j = 0; j < max_inputs.size(); ++j) {
    const double u = max_inputs(j);
    if (!(std::isfinite(u) && u > 0.0)) {
      std::ostringstream out;
      out << "BrysonWeights: max_inputs(" << j << ") = " << u
          << ", must be finite and positive (R must be positive definite)";
      throw std::invalid_argument(out.str());
    }
    weights.R(j, j) = 1.0 / (u * u);
    if (!std::isfinite(weights.R(j, j))) {
      std::ostringstream out;
      out << "BrysonWeights: max_inputs(" << j << ") = " << u
          << " is so small that 1/u^2 overflows";
      throw std::invalid_argument(out.str());
    }
  }
  return weights;
}

}  // namespace subfdc::sim
