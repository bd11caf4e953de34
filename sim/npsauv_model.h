#pragma once
// NPS AUV II: the nonlinear 6-DOF equations of motion of Healey & Lienard (1993), written as the
// sum of force terms of Fossen's vector form
//
//   M nu_dot = tau_rb(nu) + tau_hyd(nu) + tau_surf(nu, delta) + tau_prop(nu, delta, n)
//              + tau_cf(nu) + g(eta),          eta_dot = J(eta) nu.
//
// States (body frame, origin at the centre of buoyancy; NED earth frame, z down):
//   nu  = [u v w p q r]            surge, sway, heave [m/s]; roll, pitch, yaw rates [rad/s]
//   eta = [x y z phi theta psi]    north, east, down [m]; Euler angles zyx [rad]
// Inputs: rudder delta_r, stern plane delta_s, port and starboard bow planes delta_bp, delta_bs
// [rad]; propeller speed n [rad/s].
// Signs (those of the reference implementation): positive rudder turns the vehicle to port (psi
// decreases); positive stern plane pitches the nose down; positive z is deeper.
// Coefficients: VehicleDefinition (sim/data/npsauv2.vehicle names the source of each group).
// Term by term this follows T. I. Fossen's Marine Systems Simulator, CRAFT/AUV/models/npsauv.m,
// with no ocean current; tests/sim checks it against 50 derivative vectors of that implementation.

#include <Eigen/Dense>
#include <vector>

#include "sim/environment.h"
#include "sim/vehicle_definition.h"

namespace subfdc::sim {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Control-surface deflections [rad], signs as in the file header.
struct SurfaceDeflections {
  double rudder_rad = 0.0;
  double stern_plane_rad = 0.0;
  double bow_plane_port_rad = 0.0;
  double bow_plane_starboard_rad = 0.0;
};

/// Sines and cosines of the Euler angles [phi theta psi], computed once per right-hand side:
/// the restoring forces and the kinematics both need them, and they are a quarter of its cost.
struct EulerTrigonometry {
  EulerTrigonometry(double roll_rad, double pitch_rad, double yaw_rad);
  /// From eta = [x y z phi theta psi].
  explicit EulerTrigonometry(const Vector6& eta) : EulerTrigonometry(eta(3), eta(4), eta(5)) {}
  double cos_roll, sin_roll, cos_pitch, sin_pitch, cos_yaw, sin_yaw;
};

/// The propeller's influence on the hull (Healey & Lienard 1993, Eq. (3)): `epsilon` scales the
/// propeller-induced terms; `surge_coefficient` is X_prop = Cd0 (|eta| eta - 1). Both vanish at
/// the design advance ratio eta = 1, where thrust balances hull drag.
struct PropellerState {
  double epsilon = 0.0;
  double surge_coefficient = 0.0;
};

/// The equations of motion of one vehicle at one length. Immutable after construction; all
/// member functions are pure, so one model may serve many threads.
class NpsAuvModel {
 public:
  explicit NpsAuvModel(const VehicleDefinition& vehicle,
                       double water_density_kg_m3 = kSeaWaterDensity,
                       double gravity_m_s2 = kGravity);

  const VehicleDefinition& vehicle() const { return vehicle_; }
  double mass_kg() const { return mass_kg_; }

  /// M = M_RB + M_A: rigid-body mass and inertia about CO (Fossen 2021, Eq. 3.44) plus added mass
  /// from the acceleration derivatives X_udot ... N_rdot, dimensionalised by rho/2 L^3..L^5.
  const Matrix6& MassMatrix() const { return mass_matrix_; }

  /// Rigid-body Coriolis and centripetal forces, as forces on the right-hand side [N, N m].
  Vector6 RigidBodyCoriolis(const Vector6& nu) const;
  /// Lift and damping from the velocity derivatives of Table I (all but the control terms).
  Vector6 HydrodynamicForces(const Vector6& nu) const;
  /// Forces of the rudder, stern plane and bow planes at surge speed nu(0).
  Vector6 SurfaceForces(const Vector6& nu, const SurfaceDeflections& delta) const;
  /// Propeller-induced forces: the epsilon terms and the net surge force r2 u^2 X_prop.
  Vector6 PropulsionForces(const Vector6& nu, const SurfaceDeflections& delta,
                           const PropellerState& propeller) const;
  /// Cross-flow drag by strip theory over the hull (stations -L/2 ... L/2, step L / strips).
  Vector6 CrossFlowDrag(const Vector6& nu) const;
  /// Restoring forces of weight and buoyancy, -g(eta) (Fossen 2021, Eq. 4.6); yaw is not used.
  Vector6 Restoring(double weight_n, double buoyancy_n, const EulerTrigonometry& angles) const;

  /// The propeller state at surge speed u [m/s] and shaft speed n [rad/s].
  PropellerState Propeller(double u_m_s, double n_rad_s) const;

  /// Sum of every force term, the right-hand side of M nu_dot = tau.
  Vector6 TotalForce(const Vector6& nu, const EulerTrigonometry& angles,
                     const SurfaceDeflections& delta, const PropellerState& propeller,
                     double weight_minus_buoyancy_n) const;

  /// nu_dot from the full 6-DOF equations (surge included).
  Vector6 Accelerations(const Vector6& tau) const { return mass_lu_.solve(tau); }

  /// eta_dot = J(eta) nu: the zyx Euler-angle kinematics (Fossen 2021, Eq. 2.53).
  static Vector6 Kinematics(const EulerTrigonometry& angles, const Vector6& nu);
  /// Row 2 of Kinematics, z_dot = -sin(theta) u + cos(theta) sin(phi) v + cos(theta) cos(phi) w
  /// [m/s]; yaw is not used. The same bits as Kinematics(angles, nu)(2).
  static double DepthRate(const EulerTrigonometry& angles, const Vector6& nu);

 private:
  // Keeps the cross-flow direction finite in still water (npsauv.m).
  static constexpr double kCrossFlowOffset = 1e-6;
  static double Sign(double x) { return (x > 0.0) - (x < 0.0); }

  VehicleDefinition vehicle_;
  double rho_;
  double gravity_;
  double mass_kg_;
  double r2_, r3_, r4_, r5_;  // rho/2 L^k
  Matrix6 mass_matrix_;
  Eigen::PartialPivLU<Matrix6> mass_lu_;
  // The cross-flow integral's stations x_i = -L/2 + i L / strips [m] and its two drag
  // coefficients Cd_y h and Cd_z b [m], fixed by the vehicle.
  std::vector<double> stations_m_;
  double cross_flow_y_coefficient_;
  double cross_flow_z_coefficient_;
};

}  // namespace subfdc::sim

// The definitions of the force terms, the kinematics and EulerTrigonometry's constructor.
#include "sim/npsauv_model_inline.h"
