#include "sim/reconfigured_autopilot.h"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "sim/linearization.h"

namespace subfdc::sim {

namespace {

// Column of each plane surface in the vertical plane's input matrix (sim/linearization.h).
int VerticalColumn(Surface s) {
  return s == Surface::kSternPlane ? 0 : 1;
}

// Solves A x_eq + b_k u_trim = -b_j delta_j with z_eq = 0 for the unknowns [w q theta u_trim]
// (four equations, four unknowns); returns them in that order.
Eigen::Vector4d VerticalTrim(const PlaneLinearization& vert, int kept, int jammed,
                             double frozen_angle_rad) {
  Eigen::Matrix4d m;
  m << vert.A.col(0), vert.A.col(1), vert.A.col(3), vert.B.col(kept);
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(m);
  if (!lu.isInvertible()) {
    throw std::domain_error("reconfigured autopilot: the trim equations are singular: surface " +
                            std::to_string(kept) + " cannot balance the jam in the linearization");
  }
  return lu.solve(-vert.B.col(jammed) * frozen_angle_rad);
}

}  // namespace

ReconfiguredAutopilot DesignReconfiguredAutopilot(const ConstantSpeedVehicle& vehicle,
                                                  double depth_m, const AutopilotWeights& weights,
                                                  double sample_time_s, FaultKind diagnosis,
                                                  double frozen_angle_rad) {
  ReconfiguredAutopilot r;
  r.diagnosis = diagnosis;
  r.frozen_angle_rad = frozen_angle_rad;
  r.speed_m_s = vehicle.speed_m_s();
  r.flown = DesignAutopilot(vehicle, depth_m, weights, sample_time_s);
  const Surface jammed = JammedSurface(diagnosis);
  r.trim_rad[Index(jammed)] = frozen_angle_rad;
  if (jammed == Surface::kRudder) {
    r.flown.horizontal_gain.setZero();
    return r;
  }
  const Surface kept = jammed == Surface::kSternPlane ? Surface::kBowPlane : Surface::kSternPlane;
  const int j = VerticalColumn(jammed), k = VerticalColumn(kept);
  const PlaneLinearization vert = LinearizeStraightAndLevel(vehicle, depth_m).vertical;

  // The kept column of the zero-order hold's Bd is the hold of the kept column of B.
  r.vertical_plant = {r.flown.vertical_plant.A, r.flown.vertical_plant.B.col(k), sample_time_s};
  r.vertical_weights = {r.flown.vertical_weights.Q, r.flown.vertical_weights.R.block(k, k, 1, 1)};
  r.vertical_lqr = DesignDiscreteLqr(r.vertical_plant.A, r.vertical_plant.B, r.vertical_weights.Q,
                                     r.vertical_weights.R);
  r.flown.vertical_gain.setZero();
  r.flown.vertical_gain.row(k) = r.vertical_lqr.K * vert.C.inverse();

  const Eigen::Vector4d trim = VerticalTrim(vert, k, j, frozen_angle_rad);
  Eigen::Vector4d x_eq;  // [w q z theta]
  x_eq << trim(0), trim(1), 0.0, trim(2);
  r.reference_offset.head<4>() = vert.C * x_eq;
  r.trim_rad[Index(kept)] = trim(3);
  return r;
}

SurfaceAngles ReconfiguredCommand(const ReconfiguredAutopilot& design, const Measurement& reference,
                                  const Measurement& measured) {
  SurfaceAngles command =
      AutopilotCommand(design.flown, reference + design.reference_offset, measured);
  for (int s = 0; s < kSurfaceCount; ++s) command[s] += design.trim_rad[s];
  command[Index(JammedSurface(design.diagnosis))] = design.frozen_angle_rad;
  return command;
}

}  // namespace subfdc::sim
