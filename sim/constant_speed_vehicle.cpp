#include "sim/constant_speed_vehicle.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::sim {

ConstantSpeedVehicle::ConstantSpeedVehicle(const NpsAuvModel& model, double speed_m_s,
                                           BuoyancyErrorModel buoyancy_error,
                                           ActuatorDynamics dynamics)
    : model_(model), buoyancy_error_(buoyancy_error), dynamics_(dynamics) {
  set_speed_m_s(speed_m_s);
  const Matrix6& m = model_.MassMatrix();
  const Eigen::PartialPivLU<Eigen::Matrix<double, 5, 5>> lu(m.block<5, 5>(1, 1));
  constant_block_inverse_ = lu.inverse();
  inverse_times_surge_column_ = constant_block_inverse_ * m.block<5, 1>(1, 0);
}

void ConstantSpeedVehicle::set_speed_m_s(double speed_m_s) {
  if (!(speed_m_s > 0.0) || !std::isfinite(speed_m_s)) {
    throw std::invalid_argument("speed is " + std::to_string(speed_m_s) +
                                " m/s: it must be finite and positive");
  }
  speed_ = speed_m_s;
}

namespace {

// Out of line, so that the right-hand side that inlines Surge does not carry the message's
// string building.
[[noreturn, gnu::noinline, gnu::cold]] void ThrowConstraintBroken(double cross_m2_s2) {
  throw std::domain_error("constant-speed constraint broken: v^2 + w^2 = " +
                          std::to_string(cross_m2_s2) + " m^2/s^2 reaches U^2");
}

}  // namespace

double ConstantSpeedVehicle::Surge(const ConstantSpeedState& x) const {
  const double cross = x(kSway) * x(kSway) + x(kHeave) * x(kHeave);
  const double u_squared = speed_ * speed_ - cross;
  if (!(u_squared > 0.0)) ThrowConstraintBroken(cross);
  return std::sqrt(u_squared);
}

Vector6 ConstantSpeedVehicle::BodyVelocity(const ConstantSpeedState& x) const {
  Vector6 nu;
  nu << Surge(x), x.segment<5>(kSway);
  return nu;
}

// Flattened: the model's force terms, the kinematics and the trigonometry are inlined into this
// one function (npsauv_model_inline.h), each with its operations in its order, so the bits are
// those of the out-of-line calls.
[[gnu::flatten]] ConstantSpeedState ConstantSpeedVehicle::Derivative(
    const ConstantSpeedState& x, const ActuatorInput& input) const {
  const Vector6 nu = BodyVelocity(x);
  const Vector6 eta = x.segment<6>(kNorth);
  const double bow = x(kBowPlaneState);
  const SurfaceDeflections delta{x(kRudderState), x(kSternPlaneState), bow, bow};
  const EulerTrigonometry angles(eta);
  const Vector6 tau =
      model_.TotalForce(nu, angles, delta, PropellerState{},
                        buoyancy_error_.WeightMinusBuoyancy(eta(2), model_.vehicle().weight_n));

  // Rows 1..5 of M nu_dot = tau with u_dot = -(v v_dot + w w_dot) / u substituted, solved by
  // Sherman-Morrison on the constant block (see the class's members).
  const Eigen::Matrix<double, 5, 1> z = constant_block_inverse_ * tau.tail<5>();
  const Eigen::Matrix<double, 5, 1>& y = inverse_times_surge_column_;
  const double c_z = (nu(1) * z(0) + nu(2) * z(1)) / nu(0);
  const double c_y = (nu(1) * y(0) + nu(2) * y(1)) / nu(0);
  const Eigen::Matrix<double, 5, 1> accel = z + y * (c_z / (1.0 - c_y));

  ConstantSpeedState x_dot;
  x_dot.segment<5>(kSway) = accel;
  x_dot.segment<6>(kNorth) = NpsAuvModel::Kinematics(angles, nu);
  for (int s = 0; s < kSurfaceCount; ++s) {
    double rate = 0.0;
    if (!input.jammed[s] && dynamics_.time_constant_s > 0.0) {
      rate = (input.command_rad[s] - x(kRudderState + s)) / dynamics_.time_constant_s;
      if (dynamics_.rate_limit_rad_s > 0.0) {
        rate = std::clamp(rate, -dynamics_.rate_limit_rad_s, dynamics_.rate_limit_rad_s);
      }
    }
    x_dot(kRudderState + s) = rate;
  }
  return x_dot;
}

Measurement ConstantSpeedVehicle::Measure(const ConstantSpeedState& x) const {
  // The depth rate is the one measured variable that is not a state; it needs no yaw.
  const EulerTrigonometry roll_and_pitch(x(kRoll), x(kPitch), 0.0);
  Measurement y;
  y(Index(MeasuredVariable::kDepth)) = x(kDown);
  y(Index(MeasuredVariable::kPitch)) = x(kPitch);
  y(Index(MeasuredVariable::kDepthRate)) = NpsAuvModel::DepthRate(roll_and_pitch, BodyVelocity(x));
  y(Index(MeasuredVariable::kPitchRate)) = x(kPitchRate);
  y(Index(MeasuredVariable::kRoll)) = x(kRoll);
  y(Index(MeasuredVariable::kYaw)) = x(kYaw);
  y(Index(MeasuredVariable::kRollRate)) = x(kRollRate);
  y(Index(MeasuredVariable::kYawRate)) = x(kYawRate);
  return y;
}

ConstantSpeedState ConstantSpeedVehicle::Level(double depth_m, double heading_rad) {
  ConstantSpeedState x = ConstantSpeedState::Zero();
  x(kDown) = depth_m;
  x(kYaw) = heading_rad;
  return x;
}

}  // namespace subfdc::sim
