#include "render/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace subfdc::render {

double NiceStep(double span, int target_count) {
  const double raw = span / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    // A tiny tolerance keeps 0.2 / 1 from becoming 0.5 through round-off of the division.
    if (m * magnitude >= raw * (1.0 - 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

AxisTicks NiceAxis(double data_min, double data_max, int target_count, double margin_fraction,
                   bool snap) {
  double lo = std::min(data_min, data_max), hi = std::max(data_min, data_max);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double half = std::max(std::abs(hi) * 0.1, 1.0);
    lo -= half;
    hi += half;
  }
  const double margin = (hi - lo) * margin_fraction;
  lo -= margin;
  hi += margin;
  AxisTicks axis;
  axis.step = NiceStep(hi - lo, target_count);
  if (snap) {
    lo = std::floor(lo / axis.step + 1e-9) * axis.step;
    hi = std::ceil(hi / axis.step - 1e-9) * axis.step;
  }
  axis.lo = lo;
  axis.hi = hi;
  const double first = std::ceil(lo / axis.step - 1e-9);
  for (double k = first;; k += 1.0) {
    const double v = k * axis.step;
    if (v > hi + axis.step * 1e-9) break;
    axis.ticks.push_back(std::abs(v) < axis.step * 1e-9 ? 0.0 : v);
  }
  return axis;
}

std::string FormatTick(double value, double step) {
  char buffer[64];
  if (std::abs(value) < std::abs(step) * 1e-6) value = 0.0;  // round-off of k * step
  if (std::abs(value) >= 1e6 || (value != 0.0 && std::abs(value) < 1e-4)) {
    std::snprintf(buffer, sizeof buffer, "%.3g", std::abs(value));
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::abs(value));
  }
  std::string text = buffer;
  const bool zero = text.find_first_not_of("0.") == std::string::npos;
  if (value < 0 && !zero) text = "\u2212" + text;
  return text;
}

}  // namespace subfdc::render
