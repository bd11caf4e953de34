#pragma once
// Decisions at every sample on a whitened residual z_k (m channels, z_k ~ N(0, I) with no fault;
// detect/residual_whitening.h), without the block phase of the paper's Eqs. (1)-(7). Each chart
// keeps its state between samples, returns its statistic after every sample, and alarms when the
// statistic exceeds a threshold h calibrated by Monte Carlo (detect/tail_threshold.h): the
// closed-form run-length tables of these charts assume independent z_k, which a closed loop does
// not give exactly.

#include <Eigen/Dense>
#include <string_view>
#include <vector>

namespace subfdc::detect {

enum class ChartKind { kMewma, kMcusum, kWindowT2 };

/// "mewma", "mcusum", "window_t2".
std::string_view ChartKindName(ChartKind kind);

/// A chart's settings; only the field of its kind is used.
struct ChartSettings {
  ChartKind kind = ChartKind::kMewma;
  /// MEWMA smoothing lambda in (0, 1].
  double lambda = 0.1;
  /// MCUSUM reference value k >= 0 (half the shift to detect, in units of z).
  double reference = 0.5;
  /// Sliding-window T² length in samples, >= 1.
  int window = 16;

  /// Throws FieldError (validation/field_error.h) naming the field ({"lambda"}, {"reference"},
  /// {"window"} or {"kind"}), its value and the rule.
  void Validate() const;
};

/// Multivariate exponentially weighted moving average (Lowry, Woodall, Champ & Rigdon, "A
/// multivariate exponentially weighted moving average control chart", Technometrics 34(1), 1992,
/// Eqs. 1-2 with Sigma = I):
///   Z_k = lambda z_k + (1 - lambda) Z_{k-1},  Z_0 = 0,
///   T²_k = Z_k^T Sigma_Zk^-1 Z_k,  Sigma_Zk = lambda / (2 - lambda) [1 - (1 - lambda)^(2k)] I,
/// with the exact (time-varying) covariance, so early samples are not favoured.
///
/// Multivariate CUSUM of Crosier ("Multivariate generalizations of cumulative sum quality-control
/// schemes", Technometrics 30(3), 1988, Eq. 2.4 with Sigma = I):
///   C_k = || S_{k-1} + z_k ||,  S_k = 0 if C_k <= k_ref, else (S_{k-1} + z_k)(1 - k_ref / C_k),
///   Y_k = || S_k ||.
///
/// Sliding-window T² on the last n samples (Hotelling's statistic for a mean shift with known
/// covariance I; Montgomery, "Introduction to Statistical Quality Control", Sec. 11.3):
///   T²_k = n zbar_k^T zbar_k,  zbar_k = (1/n) sum_{i=k-n+1..k} z_i,
/// with n = min(window, k) while fewer samples have arrived; chi-square with m degrees of freedom
/// for independent z.
class SequentialChart {
 public:
  /// Throws std::invalid_argument for bad settings or channels < 1.
  SequentialChart(ChartSettings settings, int channels);

  /// Adds z_k (size m) and returns the chart's statistic at k.
  double Update(const Eigen::VectorXd& z);
  /// Back to no sample seen.
  void Reset();

  const ChartSettings& settings() const { return settings_; }
  long samples() const { return samples_; }

 private:
  ChartSettings settings_;
  Eigen::VectorXd state_;     ///< Z_k (MEWMA), S_k (MCUSUM), window sum (T²).
  Eigen::MatrixXd window_;    ///< Ring buffer of the last `window` z (T² only).
  double decay_power_ = 1.0;  ///< (1 - lambda)^(2k), MEWMA.
  long samples_ = 0;
};

}  // namespace subfdc::detect
