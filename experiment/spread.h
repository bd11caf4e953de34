#pragma once
// Order statistics of a sample: what campaign summaries report of delays and excursions.

#include <vector>

namespace subfdc::experiment {

/// Median, 95th percentile (linear interpolation between order statistics) and maximum of a
/// sample of values, in the values' unit; all zero when count is 0.
struct Spread {
  int count = 0;
  double median = 0.0, p95 = 0.0, max = 0.0;
};
Spread SpreadOf(std::vector<double> values);

}  // namespace subfdc::experiment
