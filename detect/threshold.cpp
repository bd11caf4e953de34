#include "detect/threshold.h"

#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::detect {

double T2Threshold(int n_var, int n_obsv, double alpha) {
  if (n_var < 1) {
    throw std::invalid_argument("T2Threshold: n_var = " + std::to_string(n_var) + " must be >= 1");
  }
  if (n_obsv <= n_var) {
    throw std::invalid_argument("T2Threshold: n_obsv = " + std::to_string(n_obsv) +
                                " must exceed n_var = " + std::to_string(n_var) +
                                " (F degrees of freedom n_obsv - n_var > 0)");
  }
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("T2Threshold: alpha = " + std::to_string(alpha) +
                                " must lie in (0, 1)");
  }
  const double p = n_var, n = n_obsv;
  const boost::math::fisher_f_distribution<double> f(p, n - p);
  const double f_alpha = boost::math::quantile(boost::math::complement(f, alpha));
  return p * (n - 1.0) * (n + 1.0) / (n * (n - p)) * f_alpha;
}

double SummaryThreshold(int n_var, int n_obsv, double alpha) {
  return n_obsv * std::log(T2Threshold(n_var, n_obsv, alpha));
}

}  // namespace subfdc::detect
