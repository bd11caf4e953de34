#pragma once
// Test problems shared by the OdeIntegrator tests.

#include <cmath>
#include <vector>

#include "sim/ode_integrator.h"

namespace subfdc::sim::ode_problems {

// Smooth, nonlinear, 12 states: six coupled damped pendulums.
inline void Pendulums(double t_s, const double* x, double* xdot) {
  for (int i = 0; i < 6; ++i) {
    const double left = i > 0 ? x[2 * (i - 1)] : 0.0;
    const double right = i < 5 ? x[2 * (i + 1)] : 0.0;
    xdot[2 * i] = x[2 * i + 1];
    xdot[2 * i + 1] = -(1.0 + 0.2 * i) * std::sin(x[2 * i]) - 0.1 * x[2 * i + 1] +
                      0.3 * (left + right - 2.0 * x[2 * i]) + 0.05 * std::cos(t_s);
  }
}

// The pendulums from x_i = 0.1 (i + 1), restarted every 0.125 s sample; every sample's state.
inline std::vector<double> SampledPendulums(OdeIntegrator& integrator, int samples) {
  std::vector<double> trajectory;
  std::vector<double> x(12);
  for (int i = 0; i < 12; ++i) x[i] = 0.1 * (i + 1);
  for (int k = 0; k < samples; ++k) {
    integrator.Restart(k * 0.125, x.data());
    integrator.AdvanceTo((k + 1) * 0.125, x.data());
    trajectory.insert(trajectory.end(), x.begin(), x.end());
  }
  return trajectory;
}

}  // namespace subfdc::sim::ode_problems
