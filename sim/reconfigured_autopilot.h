#pragma once
// The autopilot reconfigured for a diagnosed jam: the jammed surface leaves the LQR's inputs and
// its frozen angle becomes a known constant input. With the vertical plane's continuous
// linearization xdot = A x + B_k u_k + b_j delta_j (x = [w q z theta], k the surfaces kept, j the
// jammed one), the controller flies about the trimmed equilibrium that cancels the jam,
//   A x_eq + B_k u_trim = -b_j delta_j,   z_eq = 0 (depth stays on its reference),
// and regulates the deviation from it with the discrete LQR re-solved on (Ad, Bd_k) (SLICOT
// through DesignDiscreteLqr, the nominal design's Bryson weights):
//   u_k = u_trim + K_y,k (y_ref + y_eq - y),   y_eq = C x_eq,   u_j = delta_j.
// Stern plane jam: the bow planes alone take depth and pitch. Bow plane jam: the stern plane alone.
// Rudder jam: the horizontal plane has no input left, so its gain is zero and heading is not
// held (no equilibrium exists in a steady turn); the vertical plane keeps both planes.

#include <Eigen/Core>

#include "sim/autopilot.h"
#include "sim/faults.h"

namespace subfdc::sim {

struct ReconfiguredAutopilot {
  FaultKind diagnosis = FaultKind::kSternPlaneJam;
  double frozen_angle_rad = 0.0;  ///< The jammed surface's angle the design assumes.
  double speed_m_s = 0.0;         ///< The speed the design was linearized at.
  SurfaceAngles trim_rad{};       ///< u_trim on kept surfaces, delta_j on the jammed.
  Measurement reference_offset = Measurement::Zero();  ///< y_eq, added to the reference.
  /// The re-solved vertical LQR on the kept plane (empty matrices for a rudder jam, whose vertical
  /// design is the nominal one).
  DiscreteStateSpace vertical_plant;  ///< (Ad, Bd_k), Bd_k the kept columns of the nominal Bd.
  LqrWeights vertical_weights;        ///< Q as the nominal design; R of the kept surface.
  LqrGain vertical_lqr;
  /// The nominal design at the same speed with its gains replaced by the reconfigured ones:
  /// vertical_gain's row of a jammed plane and horizontal_gain under a rudder jam are zero.
  AutopilotDesign flown;
};

/// Designs the controller for `diagnosis` with the diagnosed surface frozen at frozen_angle_rad,
/// on `vehicle` (at the speed it flies after the diagnosis) linearized at depth_m.
/// @throws std::invalid_argument for bad weights or sample time (as DesignAutopilot), RiccatiError
///   if the reduced pair has no stabilizing solution, std::domain_error if the trim equations are
///   singular (the kept surface cannot balance the jam in the linearization).
ReconfiguredAutopilot DesignReconfiguredAutopilot(const ConstantSpeedVehicle& vehicle,
                                                  double depth_m, const AutopilotWeights& weights,
                                                  double sample_time_s, FaultKind diagnosis,
                                                  double frozen_angle_rad);

/// The unsaturated surface commands for one sample: u_trim + K (reference + y_eq - measured) on
/// the kept surfaces, the frozen angle on the jammed one. The yaw error is wrapped to (-pi, pi].
SurfaceAngles ReconfiguredCommand(const ReconfiguredAutopilot& design, const Measurement& reference,
                                  const Measurement& measured);

}  // namespace subfdc::sim
