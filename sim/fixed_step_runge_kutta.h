#pragma once
// Fixed-step explicit Runge-Kutta integration by Boost.Odeint, the engine behind
// OdeIntegrator::Method::kFixedStepRk3. Internal to sim/: use OdeIntegrator.
//
// The method is Bogacki-Shampine's third-order formula (P. Bogacki, L. F. Shampine, "A 3(2) pair
// of Runge-Kutta formulas", Appl. Math. Lett. 2(4), 1989), the same tableau ARKODE's adaptive
// kRungeKutta23 uses, without its embedded second-order estimate:
//
//   k1 = f(t, x),  k2 = f(t + h/2, x + h/2 k1),  k3 = f(t + 3h/4, x + 3h/4 k2),
//   x(t + h) = x + h (2/9 k1 + 1/3 k2 + 4/9 k3).
//
// Why it exists (docs/performance.md): in the sampled loop every sample boundary is a restart and
// the adaptive pair, given the sample time as its first trial step, accepts one step per sample
// almost always. Taking that step without the error test, the step-size bookkeeping and
// SUNDIALS' vector layer costs 3 rhs calls a sample instead of 4 plus ARKODE's overhead; the
// results agree with kRungeKutta23 wherever ARKODE accepts the first step (to round-off, as the
// two sum the stages in a different order). Nothing adapts: an interval [t, t_end] is covered by
// n = ceil((t_end - t) / max_step_s) equal steps (one step when max_step_s is 0), and accuracy is
// the caller's choice of max_step_s. A restart keeps nothing, so a result is a function of
// (t, x, t_end) alone.

#include <memory>

#include "sim/integrator_backend.h"

namespace subfdc::sim {

class FixedStepRungeKutta final : public IntegratorBackend {
 public:
  /// `options` must already be valid (OdeIntegrator validates them); only max_step_s and
  /// max_steps_per_call are used.
  FixedStepRungeKutta(int state_size, OdeIntegrator::RightHandSide rhs,
                      const OdeIntegrator::Options& options);
  ~FixedStepRungeKutta() override;
  FixedStepRungeKutta(const FixedStepRungeKutta&) = delete;
  FixedStepRungeKutta& operator=(const FixedStepRungeKutta&) = delete;

  void Restart(double t_s, const double* x) override;
  /// Throws OdeIntegrationError when a step leaves a non-finite state or the interval needs more
  /// than max_steps_per_call steps, or whatever the rhs threw; x is then unchanged.
  void AdvanceTo(double t_end_s, double* x) override;
  OdeIntegrator::Statistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subfdc::sim
