#pragma once
// What OdeIntegrator asks of a one-step backend (sim/explicit_runge_kutta.h,
// sim/fixed_step_runge_kutta.h). Internal to sim/: use OdeIntegrator, which checks every argument
// before it reaches a backend.

#include "sim/ode_integrator.h"

namespace subfdc::sim {

class IntegratorBackend {
 public:
  virtual ~IntegratorBackend() = default;
  /// x has the backend's state_size finite entries; t_s is finite.
  virtual void Restart(double t_s, const double* x) = 0;
  /// Integrates to exactly t_end_s (finite, >= the current time) and writes x(t_end_s) to x.
  /// Throws OdeIntegrationError, or whatever the rhs threw.
  virtual void AdvanceTo(double t_end_s, double* x) = 0;
  virtual OdeIntegrator::Statistics statistics() const = 0;
};

}  // namespace subfdc::sim
