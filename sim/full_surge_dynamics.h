#pragma once
// Speed mode (a): the full 6-DOF equations with surge dynamics and propeller thrust, in the state
// layout of the reference implementation (Fossen's MSS npsauv.m), whose derivative vectors the
// tests reproduce:
//   x  = [u v w p q r  x y z  phi theta psi  delta_r delta_s delta_bp delta_bs  n]
//        m/s, rad/s, m, rad, rad (actuator states), rpm (propeller)
//   ui = [delta_r delta_s delta_bp delta_bs] commands [rad], n command [rpm]
// Actuators follow their commands with a first-order lag; the deflection that acts on the hull is
// the actuator state clipped to its limit.

#include <Eigen/Dense>

#include "sim/environment.h"
#include "sim/npsauv_model.h"

namespace subfdc::sim {

using FullSurgeState = Eigen::Matrix<double, 17, 1>;
using FullSurgeInput = Eigen::Matrix<double, 5, 1>;

/// Actuator limits (four surfaces [rad], propeller [rpm]) and the common lag time constant [s].
/// Defaults are the reference implementation's: 20 deg on every surface, 1500 rpm, 0.1 s.
struct FullSurgeActuators {
  FullSurgeInput limits = (FullSurgeInput() << 20.0 * kDegToRad, 20.0 * kDegToRad, 20.0 * kDegToRad,
                           20.0 * kDegToRad, 1500.0)
                              .finished();
  double time_constant_s = 0.1;
};

/// dx/dt of the 17-state model. `buoyancy_error` adds a depth-dependent weight minus buoyancy
/// (zero in the reference).
FullSurgeState FullSurgeDerivative(const NpsAuvModel& model, const FullSurgeState& x,
                                   const FullSurgeInput& ui,
                                   const FullSurgeActuators& actuators = {},
                                   const BuoyancyErrorModel& buoyancy_error = {});

}  // namespace subfdc::sim
