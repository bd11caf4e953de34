#pragma once

namespace subfdc::detect {

/// Eq. (7): T²_threshold = n_var (n_obsv - 1)(n_obsv + 1) / (n_obsv (n_obsv - n_var))
/// * F_alpha(n_var, n_obsv - n_var), where F_alpha is the upper-alpha quantile of the F
/// distribution (the 100(1 - alpha) % point), from Boost.Math. Throws std::invalid_argument unless
/// n_var >= 1, n_obsv > n_var and 0 < alpha < 1.
double T2Threshold(int n_var, int n_obsv, double alpha);

/// Eq. (6): the block summary threshold n_obsv * ln(T²_threshold).
double SummaryThreshold(int n_var, int n_obsv, double alpha);

}  // namespace subfdc::detect
