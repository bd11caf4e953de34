#include "api/units.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sim/measured_variables.h"

namespace subfdc::api {

double ToWire(double si_value, double factor) {
  if (factor == 1.0 || !std::isfinite(si_value)) return si_value;
  const double wire = si_value / factor;
  // The shortest decimal (12 to 17 digits) that converts back to the same SI double.
  for (int digits = 12; digits <= 17; ++digits) {
    char text[40];
    std::snprintf(text, sizeof text, "%.*g", digits, wire);
    const double candidate = std::strtod(text, nullptr);
    if (candidate * factor == si_value) return candidate;
  }
  // No decimal does (1 m is no exact number of feet); a neighbouring double may.
  double up = wire, down = wire;
  for (int step = 0; step < 4; ++step) {
    if (up * factor == si_value) return up;
    if (down * factor == si_value) return down;
    up = std::nextafter(up, HUGE_VAL);
    down = std::nextafter(down, -HUGE_VAL);
  }
  return wire;
}

VariableUnit MeasuredVariableUnit(int variable_index) {
  using sim::MeasuredVariable;
  switch (static_cast<MeasuredVariable>(variable_index)) {
    case MeasuredVariable::kDepth:
      return {"ft", kFt};
    case MeasuredVariable::kDepthRate:
      return {"ft_s", kFt};
    case MeasuredVariable::kPitch:
    case MeasuredVariable::kRoll:
    case MeasuredVariable::kYaw:
      return {"deg", kDeg};
    case MeasuredVariable::kPitchRate:
    case MeasuredVariable::kRollRate:
    case MeasuredVariable::kYawRate:
      return {"deg_s", kDeg};
  }
  return {"", 1.0};
}

}  // namespace subfdc::api
