#pragma once

#include <string>
#include <vector>

namespace subfdc::render {

/// A linear axis: the displayed range and the "nice" tick values inside it.
struct AxisTicks {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.1;
  std::vector<double> ticks;  // multiples of step in [lo, hi], increasing
};

/// The 1-2-5 step (1, 2 or 5 times a power of ten) closest above span / target_count.
/// Requires span > 0 and target_count >= 1.
double NiceStep(double span, int target_count);

/// An axis covering [data_min, data_max] widened by margin_fraction of the span on each side,
/// with about target_count ticks. A degenerate range (min == max) is widened around the value.
/// With snap, the range is rounded out to whole ticks (the 3-D box of the trajectory).
AxisTicks NiceAxis(double data_min, double data_max, int target_count, double margin_fraction,
                   bool snap = false);

/// A tick value printed with as many decimals as `step` needs and a true minus sign ("−").
std::string FormatTick(double value, double step);

}  // namespace subfdc::render
