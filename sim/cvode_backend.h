#pragma once
// Variable-step, variable-order integration by SUNDIALS CVODE (v6), the engine behind
// OdeIntegrator::Method::kAdams and kBdf. Internal to sim/: use OdeIntegrator.
//
// kAdams is Adams-Moulton (orders 1-12) with a fixed-point corrector: no Jacobian, no linear
// algebra, for non-stiff problems. kBdf is BDF (orders 1-5) with a Newton corrector on a dense
// difference-quotient Jacobian, for stiff ones. Both are multistep methods: each Restart is a
// CVodeReInit, which forgets the step history and starts again at order 1, so in a sampled loop
// restarted at every sample they rebuild their order every sample (docs/performance.md, and
// sim/explicit_runge_kutta.h for the one-step methods that lose nothing there). CVode never steps
// beyond the AdvanceTo target (it is set as the stop time). CVODE's counters restart at every
// ReInit: the backend folds them into its totals first.

#include <memory>

#include "sim/integrator_backend.h"

namespace subfdc::sim {

class CvodeBackend final : public IntegratorBackend {
 public:
  /// `options` must already be valid and name kAdams or kBdf (OdeIntegrator sees to both).
  /// initial_step_s = 0 and max_step_s = 0 leave the first step and the largest step to CVODE.
  /// @throws OdeIntegrationError if SUNDIALS cannot create or configure its objects.
  CvodeBackend(int state_size, OdeIntegrator::RightHandSide rhs,
               const OdeIntegrator::Options& options);
  ~CvodeBackend() override;
  CvodeBackend(const CvodeBackend&) = delete;
  CvodeBackend& operator=(const CvodeBackend&) = delete;

  void Restart(double t_s, const double* x) override;
  /// Throws OdeIntegrationError on a CVODE failure (x is then unchanged), or whatever the rhs
  /// threw.
  void AdvanceTo(double t_end_s, double* x) override;
  OdeIntegrator::Statistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subfdc::sim
