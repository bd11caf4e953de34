#pragma once
// Adaptive explicit Runge-Kutta integration by SUNDIALS ARKODE (ERKStep, v6), the engine behind
// OdeIntegrator::Method::kRungeKutta23 / kRungeKutta45. Internal to sim/: use OdeIntegrator.
//
// Why it exists (docs/performance.md): the vehicle is non-stiff and smooth within a sample, but the
// sampled autopilot makes every 0.125 s boundary a discontinuity. CVODE's multistep Adams method
// restarts there at order 1 and rebuilds its history every sample (~12 rhs calls a sample); a
// one-step method loses nothing at a restart, and with the sample time as its first trial step it
// usually covers the sample in one embedded step that passes the error test.
//
// Why the first step is not "the whole interval" by default: an embedded error estimate can vanish
// by coincidence for one step size (Bogacki-Shampine on x' = -x with h = 1 estimates exactly 0),
// and a long interval would then be accepted in one inaccurate step. Callers who know their time
// scale (a sample of a slow vehicle) set initial_step_s; others get ARKODE's estimate.
//
// Each Restart is an ERKStepReInit: no step size or error history survives it, so the result of an
// AdvanceTo is a function of (t, x, t_end) alone. Snapshots of a vehicle loop at sample boundaries
// (sim/vehicle_loop.h) rely on that. ERKStep's counters restart there too: they are folded into the
// totals first. The callbacks, the flag check and the failure message are those of the CVODE
// backend (sim/sundials_callbacks.h).

#include <memory>

#include "sim/integrator_backend.h"

namespace subfdc::sim {

class ExplicitRungeKutta final : public IntegratorBackend {
 public:
  /// `options` must already be valid (OdeIntegrator validates them). The embedded pair is
  /// Bogacki-Shampine 3(2) (4 stages) for kRungeKutta23, Dormand-Prince 5(4) (7 stages) for
  /// kRungeKutta45. initial_step_s = 0 lets ARKODE estimate the first step after each Restart
  /// (a few rhs calls); the vehicle loop passes its sample time instead (sim/scenario.h).
  ExplicitRungeKutta(int state_size, OdeIntegrator::RightHandSide rhs,
                     const OdeIntegrator::Options& options);
  ~ExplicitRungeKutta() override;
  ExplicitRungeKutta(const ExplicitRungeKutta&) = delete;
  ExplicitRungeKutta& operator=(const ExplicitRungeKutta&) = delete;

  /// x has state_size finite entries (checked by OdeIntegrator).
  void Restart(double t_s, const double* x) override;
  /// Integrates to exactly t_end_s (>= the current time). Throws OdeIntegrationError on an ARKODE
  /// failure (x is then unchanged), or whatever the rhs threw.
  void AdvanceTo(double t_end_s, double* x) override;
  OdeIntegrator::Statistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subfdc::sim
