#include "sim/full_surge_dynamics.h"

namespace subfdc::sim {

// Flattened as ConstantSpeedVehicle::Derivative is: one function, the same operations.
[[gnu::flatten]] FullSurgeState FullSurgeDerivative(const NpsAuvModel& model,
                                                    const FullSurgeState& x,
                                                    const FullSurgeInput& ui,
                                                    const FullSurgeActuators& actuators,
                                                    const BuoyancyErrorModel& buoyancy_error) {
  const FullSurgeInput applied = x.tail<5>().cwiseMax(-actuators.limits).cwiseMin(actuators.limits);
  const SurfaceDeflections delta{applied(0), applied(1), applied(2), applied(3)};
  const double n_rad_s = applied(4) / 60.0 * 2.0 * kPi;

  const Vector6 nu = x.head<6>();
  const Vector6 eta = x.segment<6>(6);
  const PropellerState propeller = model.Propeller(nu(0), n_rad_s);
  const EulerTrigonometry angles(eta);
  const Vector6 tau =
      model.TotalForce(nu, angles, delta, propeller,
                       buoyancy_error.WeightMinusBuoyancy(eta(2), model.vehicle().weight_n));
  FullSurgeState x_dot;
  x_dot << model.Accelerations(tau), NpsAuvModel::Kinematics(angles, nu),
      (ui - applied) / actuators.time_constant_s;
  return x_dot;
}

}  // namespace subfdc::sim
