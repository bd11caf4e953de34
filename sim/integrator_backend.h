#pragma once
// What OdeIntegrator asks of the engine behind a Method: one backend per library, CVODE
// (sim/cvode_backend.h), ARKODE ERKStep (sim/explicit_runge_kutta.h) and Boost.Odeint
// (sim/fixed_step_runge_kutta.h). Internal to sim/: use OdeIntegrator, which checks every argument
// and the order of the calls before they reach a backend, and keeps the time and the
// started/failed state. A backend is called once per Restart and AdvanceTo (one virtual call);
// the rhs is called from inside the engine, never through this interface.

#include "sim/ode_integrator.h"

namespace subfdc::sim {

class IntegratorBackend {
 public:
  virtual ~IntegratorBackend() = default;
  /// x has the backend's state_size finite entries; t_s is finite. Forgets all step history.
  virtual void Restart(double t_s, const double* x) = 0;
  /// Integrates to exactly t_end_s (finite, >= the current time) and writes x(t_end_s) to x.
  /// Throws OdeIntegrationError, or whatever the rhs threw.
  virtual void AdvanceTo(double t_end_s, double* x) = 0;
  /// Cumulative since construction (a backend folds its engine's counters into its totals with
  /// Statistics::operator+=).
  virtual OdeIntegrator::Statistics statistics() const = 0;
};

}  // namespace subfdc::sim
