#include "sim/explicit_runge_kutta.h"

#include <arkode/arkode_erkstep.h>

#include <utility>

#include "sim/sundials_callbacks.h"

namespace subfdc::sim {

struct ExplicitRungeKutta::Impl : SundialsCallbacks {
  Impl(int state_size, OdeIntegrator::RightHandSide rhs, const OdeIntegrator::Options& options)
      : SundialsCallbacks(state_size, options.absolute_tolerances, std::move(rhs),
                          ERKStepGetReturnFlagName),
        initial_step_s(options.initial_step_s) {}
  ~Impl() {
    if (arkode != nullptr) ERKStepFree(&arkode);  // Before the vectors and their context.
  }

  double initial_step_s = 0.0;
  void* arkode = nullptr;

  // ERKStep's counters since the last (Re)Init.
  OdeIntegrator::Statistics SinceLastInit() const {
    OdeIntegrator::Statistics s;
    ERKStepGetNumSteps(arkode, &s.steps);
    ERKStepGetNumRhsEvals(arkode, &s.rhs_evaluations);
    ERKStepGetNumErrTestFails(arkode, &s.error_test_failures);
    return s;
  }
};

ExplicitRungeKutta::ExplicitRungeKutta(int state_size, OdeIntegrator::RightHandSide rhs,
                                       const OdeIntegrator::Options& options)
    : impl_(std::make_unique<Impl>(state_size, std::move(rhs), options)) {
  Impl& impl = *impl_;
  impl.arkode =
      ERKStepCreate(SundialsCallbacks::Rhs, 0.0, impl.vectors.state(), impl.vectors.context());
  if (impl.arkode == nullptr) throw OdeIntegrationError("OdeIntegrator: ERKStepCreate failed");
  void* mem = impl.arkode;
  impl.Check(
      ERKStepSetErrHandlerFn(mem, SundialsCallbacks::Error, static_cast<SundialsCallbacks*>(&impl)),
      "ERKStepSetErrHandlerFn");
  impl.Check(ERKStepSetUserData(mem, static_cast<SundialsCallbacks*>(&impl)), "ERKStepSetUserData");
  impl.Check(ERKStepSetTableNum(mem, options.method == OdeIntegrator::Method::kRungeKutta23
                                         ? ARKODE_BOGACKI_SHAMPINE_4_2_3
                                         : ARKODE_DORMAND_PRINCE_7_4_5),
             "ERKStepSetTableNum");
  if (impl.vectors.absolute_tolerances() == nullptr) {
    impl.Check(ERKStepSStolerances(mem, options.relative_tolerance, options.absolute_tolerance),
               "ERKStepSStolerances");
  } else {
    impl.Check(
        ERKStepSVtolerances(mem, options.relative_tolerance, impl.vectors.absolute_tolerances()),
        "ERKStepSVtolerances");
  }
  impl.Check(ERKStepSetMaxNumSteps(mem, options.max_steps_per_call), "ERKStepSetMaxNumSteps");
  // The first trial step may be the whole interval: allow the shrinking it may take.
  impl.Check(ERKStepSetMaxErrTestFails(mem, 50), "ERKStepSetMaxErrTestFails");
  if (options.max_step_s > 0.0) {
    impl.Check(ERKStepSetMaxStep(mem, options.max_step_s), "ERKStepSetMaxStep");
  }
}

ExplicitRungeKutta::~ExplicitRungeKutta() = default;

void ExplicitRungeKutta::Restart(double t_s, const double* x) {
  Impl& impl = *impl_;
  void* mem = impl.arkode;
  impl.Restart(t_s, x, impl.SinceLastInit(), "ERKStepReInit", [mem](double t0_s, N_Vector state) {
    return ERKStepReInit(mem, SundialsCallbacks::Rhs, t0_s, state);
  });
}

void ExplicitRungeKutta::AdvanceTo(double t_end_s, double* x) {
  Impl& impl = *impl_;
  void* mem = impl.arkode;
  const auto evolve = [&impl, mem](double t_to_s, N_Vector state, realtype* t_reached_s) {
    // 0 keeps ARKODE's own estimate. A given first step is clamped to the interval by tstop.
    impl.Check(ERKStepSetInitStep(mem, impl.initial_step_s), "ERKStepSetInitStep");
    impl.Check(ERKStepSetStopTime(mem, t_to_s), "ERKStepSetStopTime");
    return ERKStepEvolve(mem, t_to_s, state, t_reached_s, ARK_NORMAL);
  };
  impl.AdvanceTo(t_end_s, x, "ERKStepEvolve", evolve);
}

OdeIntegrator::Statistics ExplicitRungeKutta::statistics() const {
  return impl_->Totals(impl_->SinceLastInit());
}

}  // namespace subfdc::sim
