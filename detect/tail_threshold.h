#pragma once
// Thresholds for a target false-alarm probability per run, from the largest statistic of each of
// N no-fault calibration runs, and the binomial bound that goes with a measured false-alarm count.

#include <vector>

namespace subfdc::detect {

/// Gumbel (type I extreme value, largest) distribution: F(x) = exp(-exp(-(x - location) / scale)).
struct GumbelFit {
  double location = 0.0;
  double scale = 1.0;
};

/// Maximum-likelihood fit of a Gumbel distribution to `maxima` (NIST/SEMATECH e-Handbook of
/// Statistical Methods, Sec. 1.3.6.6.16; the same estimator as scipy.stats.gumbel_r.fit): scale
/// beta solves beta = xbar - sum x_i e^(-x_i/beta) / sum e^(-x_i/beta), found by Boost's TOMS 748
/// root finder, and location = -beta ln(mean e^(-x_i/beta)). The largest of many weakly dependent
/// statistics is close to Gumbel when their own tail is exponential-like (chi-square, the norm of
/// a Gaussian vector), the case of every chart in sequential_statistics.h. Throws
/// std::invalid_argument for fewer than 10 values, a non-finite value, or values all equal.
GumbelFit FitGumbel(const std::vector<double>& maxima);

/// The threshold h that a run's largest statistic exceeds with probability `p_per_run` under the
/// fit: h = location - scale ln(-ln(1 - p)) (Boost.Math extreme_value_distribution quantile of
/// the complement). Throws std::invalid_argument unless 0 < p_per_run < 1.
double GumbelThreshold(const GumbelFit& fit, double p_per_run);

/// One-sided 95 % (or `confidence`) Clopper-Pearson upper bound on a binomial probability after
/// `events` in `trials`: the `confidence` quantile of Beta(events + 1, trials - events), and 1
/// when events == trials (Clopper & Pearson, Biometrika 26, 1934). With no event it is
/// 1 - (1 - confidence)^(1/trials), about 3 / trials at 95 % (why a false-alarm count is reported
/// with it: docs/design-notes.md#false-alarm-rates). Throws std::invalid_argument unless
/// 0 <= events <= trials, trials >= 1 and 0 < confidence < 1.
double BinomialUpperBound(long events, long trials, double confidence = 0.95);

}  // namespace subfdc::detect
