#pragma once
// Faults injected into the "real" vehicle: a control surface jams at a given time, either at its
// current angle (the paper: "jammed at its current value at that time") or at a given angle.

#include <optional>
#include <string_view>

#include "sim/actuators.h"

namespace subfdc::sim {

enum class FaultKind { kSternPlaneJam, kRudderJam, kBowPlaneJam };

inline constexpr std::string_view FaultKindName(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSternPlaneJam:
      return "stern_plane_jam";
    case FaultKind::kRudderJam:
      return "rudder_jam";
    case FaultKind::kBowPlaneJam:
      return "bow_plane_jam";
  }
  return "unknown";
}

/// The kind whose FaultKindName is `name`, if any.
inline constexpr std::optional<FaultKind> FaultKindFromName(std::string_view name) {
  for (FaultKind kind :
       {FaultKind::kSternPlaneJam, FaultKind::kRudderJam, FaultKind::kBowPlaneJam}) {
    if (FaultKindName(kind) == name) return kind;
  }
  return std::nullopt;
}

inline constexpr Surface JammedSurface(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSternPlaneJam:
      return Surface::kSternPlane;
    case FaultKind::kRudderJam:
      return Surface::kRudder;
    case FaultKind::kBowPlaneJam:
      return Surface::kBowPlane;
  }
  return Surface::kRudder;
}

/// A jam from time_s on. Without `angle_rad` the surface freezes at its angle at time_s; a given
/// angle must lie within the surface's limit.
struct Fault {
  FaultKind kind = FaultKind::kSternPlaneJam;
  double time_s = 0.0;
  std::optional<double> angle_rad;
  bool operator==(const Fault&) const = default;
};

}  // namespace subfdc::sim
