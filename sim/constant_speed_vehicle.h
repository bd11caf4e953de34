#pragma once
// Speed mode (b), the paper's (Section 3.A): total speed U = sqrt(u^2 + v^2 + w^2) is held
// constant; sway, heave and the angular rates come from the equations of motion and the surge
// speed from the constraint, u = sqrt(U^2 - v^2 - w^2). The surge equation is dropped; in the other
// five rows u_dot is not neglected but replaced by its value on the constraint,
// u_dot = -(v v_dot + w w_dot) / u, so the motion is the exact constrained motion. The propeller
// runs at its design advance ratio (epsilon = 0): thrust balances drag by assumption.
//
// State (14): [v w p q r | x y z phi theta psi | delta_r delta_s delta_b]
//   m/s, rad/s | m (NED), rad | rad (applied deflections; the bow planes move together).

#include <Eigen/Core>

#include "sim/actuators.h"
#include "sim/environment.h"
#include "sim/measured_variables.h"
#include "sim/npsauv_model.h"

namespace subfdc::sim {

inline constexpr int kConstantSpeedStateSize = 14;
using ConstantSpeedState = Eigen::Matrix<double, kConstantSpeedStateSize, 1>;

/// Index of the first element of each part of ConstantSpeedState.
enum ConstantSpeedIndex : int {
  kSway = 0,
  kHeave,
  kRollRate,
  kPitchRate,
  kYawRate,
  kNorth,
  kEast,
  kDown,
  kRoll,
  kPitch,
  kYaw,
  kRudderState,
  kSternPlaneState,
  kBowPlaneState,
};

/// What drives the actuator states within one sample.
struct ActuatorInput {
  SurfaceAngles command_rad{};  ///< Saturated commands.
  std::array<bool, kSurfaceCount> jammed{};
};

class ConstantSpeedVehicle {
 public:
  /// Throws std::invalid_argument unless speed is finite and positive.
  ConstantSpeedVehicle(const NpsAuvModel& model, double speed_m_s,
                       BuoyancyErrorModel buoyancy_error, ActuatorDynamics dynamics);

  double speed_m_s() const { return speed_; }
  /// Changes U from the next evaluation on (u follows from the constraint; v, w and the rates are
  /// states and do not jump). Throws std::invalid_argument unless finite and positive.
  void set_speed_m_s(double speed_m_s);
  const NpsAuvModel& model() const { return model_; }
  const ActuatorDynamics& actuator_dynamics() const { return dynamics_; }

  /// u from the speed constraint. Throws std::domain_error if v^2 + w^2 >= U^2.
  double Surge(const ConstantSpeedState& x) const;
  /// The full body velocity [u v w p q r].
  Vector6 BodyVelocity(const ConstantSpeedState& x) const;
  /// dx/dt. Jammed surfaces, and every surface when there is no lag, have zero rate.
  ConstantSpeedState Derivative(const ConstantSpeedState& x, const ActuatorInput& input) const;
  /// The true values of the eight measured variables.
  Measurement Measure(const ConstantSpeedState& x) const;
  /// Straight and level at depth_m, heading psi, with surfaces at zero.
  static ConstantSpeedState Level(double depth_m, double heading_rad);

 private:
  const NpsAuvModel& model_;
  // Rows 1..5 of M nu_dot = tau with u_dot = -(v v_dot + w w_dot) / u substituted give the system
  // (A - b c^T) a = tau[1..5] for a = [v_dot w_dot p_dot q_dot r_dot]: A = M[1..5, 1..5] and
  // b = M[1..5, 0] are constant, c = [v/u, w/u, 0, 0, 0] is not. A is inverted once; each
  // Derivative applies Sherman-Morrison (Golub & Van Loan, Matrix Computations, 4th ed., 2.1.4):
  //   a = z + y (c^T z) / (1 - c^T y),   z = A^-1 tau[1..5],   y = A^-1 b.
  Eigen::Matrix<double, 5, 5> constant_block_inverse_;
  Eigen::Matrix<double, 5, 1> inverse_times_surge_column_;  // y
  double speed_;
  BuoyancyErrorModel buoyancy_error_;
  ActuatorDynamics dynamics_;
};

}  // namespace subfdc::sim
