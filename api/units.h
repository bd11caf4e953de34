#pragma once
// Units at the wire. The API speaks the paper's units (feet, knots, degrees) and seconds; every
// field name ends in its unit. Libraries are SI with angles in radians; these factors convert
// wire -> SI by multiplication and SI -> wire by ToWire.

#include "sim/environment.h"

namespace subfdc::api {

inline constexpr double kFt = sim::kFeetToMeters;            ///< m per ft.
inline constexpr double kKn = sim::kKnotsToMetersPerSecond;  ///< m/s per knot.
inline constexpr double kDeg = sim::kDegToRad;               ///< rad per degree.
inline constexpr double kOne = 1.0;

/// SI value -> wire value: the decimal of fewest digits (12 to 17) near value / factor that
/// converts back (x factor) to the same SI double. So a wire value that went in (200 ft) comes
/// back as written, not 200.00000000000003, and re-parsing the output reproduces the SI value bit
/// for bit; when no decimal does, value / factor.
double ToWire(double value_si, double factor);

/// The wire unit suffix and factor of each measured variable (depth -> "ft", pitch -> "deg",
/// depth_rate -> "ft_s", pitch_rate -> "deg_s", ...), in the order of sim::MeasuredVariable.
struct VariableUnit {
  const char* suffix;
  double factor;
};
VariableUnit MeasuredVariableUnit(int variable_index);

}  // namespace subfdc::api
