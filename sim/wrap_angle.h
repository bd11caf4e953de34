#pragma once
// An angle wrapped to [-pi, pi]: the heading error the autopilot steers on, and the one a
// recovery is judged by.

#include <cmath>

#include "sim/environment.h"

namespace subfdc::sim {

/// The angle a - 2 pi n [rad] nearest zero, a = angle_rad and n the integer nearest a / (2 pi)
/// (ties to even): `std::remainder(a, 2 pi)`, with 2 pi the double 2 * kPi (exact). For
/// |a| <= kPi, |a / (2 pi)| <= 1/2 exactly, so n = 0 and the remainder is a itself, bit for bit (a
/// signed zero keeps its sign); that case, almost every heading error, returns without the library
/// call, which took about 2 % of a 1000 s run (docs/performance.md). NaN stays NaN, an infinity
/// becomes NaN.
inline double WrapAngle(double angle_rad) {
  if (std::abs(angle_rad) <= kPi) return angle_rad;
  return std::remainder(angle_rad, 2.0 * kPi);
}

}  // namespace subfdc::sim
