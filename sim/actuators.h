#pragma once
// The three control surfaces the autopilot commands (the paper's Section 3.A): rudder, stern plane
// and bow plane (the port and starboard bow planes of the NPS AUV II move together), with their
// saturation limits and optional actuator dynamics.

#include <array>

#include "sim/environment.h"

namespace subfdc::sim {

enum class Surface : int { kRudder = 0, kSternPlane = 1, kBowPlane = 2 };
inline constexpr int kSurfaceCount = 3;
inline constexpr int Index(Surface s) {
  return static_cast<int>(s);
}

/// One value per surface, indexed by Surface [rad].
using SurfaceAngles = std::array<double, kSurfaceCount>;

/// Deflection limits [rad]; the paper saturates at +-35, +-20 and +-25 deg.
struct SurfaceLimits {
  SurfaceAngles max_deflection_rad = {35.0 * kDegToRad, 20.0 * kDegToRad, 25.0 * kDegToRad};
  bool operator==(const SurfaceLimits&) const = default;
};

/// Actuator dynamics. With no lag (time constant 0) a surface takes its saturated command at the
/// start of each sample and holds it (a rate limit then limits the change per sample); with a lag
/// it follows delta_dot = clamp((command - delta) / T, -rate, +rate) within the sample. The paper
/// models neither, so both are off by default.
struct ActuatorDynamics {
  double time_constant_s = 0.0;   ///< 0: none.
  double rate_limit_rad_s = 0.0;  ///< 0: none.
  bool operator==(const ActuatorDynamics&) const = default;
};

}  // namespace subfdc::sim
