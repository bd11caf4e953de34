#include "experiment/spread.h"

#include <algorithm>
#include <boost/math/statistics/univariate_statistics.hpp>
#include <cmath>

namespace subfdc::experiment {

Spread SpreadOf(std::vector<double> values) {
  Spread out;
  out.count = static_cast<int>(values.size());
  if (values.empty()) return out;
  out.median = boost::math::statistics::median(values);
  std::sort(values.begin(), values.end());  // median() only partially orders.
  const double position = 0.95 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  out.p95 =
      values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
  out.max = values.back();
  return out;
}

}  // namespace subfdc::experiment
