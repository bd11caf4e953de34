#pragma once
// The LQR autopilot of the paper (Section 3.A), sampled every 0.125 s with zero-order hold:
//   vertical plane   {depth, pitch, depth rate, pitch rate} -> {stern plane, bow plane}
//   horizontal plane {roll, yaw, roll rate, yaw rate}       -> {rudder}
// Control = gain x (reference - measured). The gains come from a discrete LQR on the constant-speed
// model linearized about straight and level flight (sim/linearization.h) with Bryson weights: the
// largest acceptable error of each measured variable and the largest acceptable deflection of each
// surface. In the vertical plane the measured variables are an invertible map of the state
// [w q z theta], so the state gain converts exactly to a gain on measurements. In the horizontal
// plane sway velocity v is not measured; its gain is dropped (that loop stays
// stable, and the test checks the eigenvalues of the loop as flown). Why this design:
// docs/design-notes.md#autopilot; why there is no integral action:
// docs/design-notes.md#no-integral-action.

#include <Eigen/Core>

#include "sim/actuators.h"
#include "sim/constant_speed_vehicle.h"
#include "sim/lqr.h"
#include "sim/measured_variables.h"
#include "sim/zero_order_hold.h"

namespace subfdc::sim {

/// Bryson weights. Invariants: every entry finite and positive.
struct AutopilotWeights {
  Measurement max_error;             ///< Per measured variable, SI (m, rad, m/s, rad/s).
  SurfaceAngles max_deflection_rad;  ///< Per surface.

  /// Throws FieldError naming the entry that is not finite and positive: path {"max_error", i}
  /// (i a MeasuredVariable index) or {"max_deflection_rad", s} (s a Surface index).
  void Validate() const;
  bool operator==(const AutopilotWeights&) const = default;
};

/// The defaults of the paper scenario (documented in README.md, "Autopilot").
AutopilotWeights DefaultAutopilotWeights();

struct AutopilotDesign {
  Eigen::Matrix<double, 2, 4> vertical_gain;    ///< [stern; bow] from [z theta zdot q] errors.
  Eigen::Matrix<double, 1, 4> horizontal_gain;  ///< [rudder] from [phi psi p r] errors.
  DiscreteStateSpace vertical_plant;
  DiscreteStateSpace horizontal_plant;
  LqrWeights vertical_weights;    ///< Q on [w q z theta] (= C' Q_y C), R on [delta_s delta_b].
  LqrWeights horizontal_weights;  ///< Q on [v p r phi psi], R on [delta_r].
  LqrGain vertical_lqr;
  LqrGain horizontal_lqr;
  /// Eigenvalues of the horizontal loop as flown (sway gain dropped); |z| < 1 when stable.
  Eigen::VectorXcd horizontal_flown_eigenvalues;
};

/// Designs both planes at depth_m for the vehicle's speed. Throws std::invalid_argument for bad
/// weights or sample time, RiccatiError if the Riccati equation has no stabilizing solution.
AutopilotDesign DesignAutopilot(const ConstantSpeedVehicle& vehicle, double depth_m,
                                const AutopilotWeights& weights, double sample_time_s);

/// The unsaturated surface commands for one sample. The yaw error is wrapped to (-pi, pi].
SurfaceAngles AutopilotCommand(const AutopilotDesign& design, const Measurement& reference,
                               const Measurement& measured);

}  // namespace subfdc::sim
