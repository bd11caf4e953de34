#pragma once
// The eight measured variables of the paper (Section 3.A): {depth, pitch, depth rate, pitch rate}
// for the vertical plane and {roll, yaw, roll rate, yaw rate} for the horizontal plane. They feed
// the autopilot and, as columns, the detector. SI: m, rad, m/s, rad/s. Depth rate is dz/dt of the
// NED position (positive diving); the angular rates are the body rates q, p, r a gyro measures.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

namespace subfdc::sim {

enum class MeasuredVariable : int {
  kDepth = 0,
  kPitch,
  kDepthRate,
  kPitchRate,
  kRoll,
  kYaw,
  kRollRate,
  kYawRate,
};

inline constexpr int kMeasuredVariableCount = 8;
using Measurement = Eigen::Matrix<double, kMeasuredVariableCount, 1>;

/// SI names (`depth_m`, `pitch_rad`, ...), in the order of MeasuredVariable.
inline constexpr std::array<std::string_view, kMeasuredVariableCount> kMeasuredVariableNames = {
    "depth_m",  "pitch_rad", "depth_rate_m_s",  "pitch_rate_rad_s",
    "roll_rad", "yaw_rad",   "roll_rate_rad_s", "yaw_rate_rad_s"};

/// Short names without units (`depth`, `pitch`, `depth_rate`, ...), in the same order.
inline constexpr std::array<std::string_view, kMeasuredVariableCount> kMeasuredVariableKeys = {
    "depth", "pitch", "depth_rate", "pitch_rate", "roll", "yaw", "roll_rate", "yaw_rate"};

inline constexpr int Index(MeasuredVariable v) {
  return static_cast<int>(v);
}

/// The variable whose short key is `key`, if any.
inline std::optional<MeasuredVariable> MeasuredVariableFromKey(std::string_view key) {
  for (int i = 0; i < kMeasuredVariableCount; ++i) {
    if (kMeasuredVariableKeys[i] == key) return static_cast<MeasuredVariable>(i);
  }
  return std::nullopt;
}

}  // namespace subfdc::sim
