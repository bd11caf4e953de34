#include "sim/explicit_runge_kutta.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <utility>

#include "sim/sundials_callbacks.h"

namespace subfdc::sim {

struct ExplicitRungeKutta::Impl : SundialsCallbacks {
  double initial_step_s = 0.0;
  double max_step_s = 0.0;
  SUNContext context = nullptr;
  N_Vector state = nullptr;
  N_Vector absolute_tolerances = nullptr;
  void* arkode = nullptr;
  double t_s = 0.0;

  ~Impl() {
    if (arkode != nullptr) ERKStepFree(&arkode);
    if (absolute_tolerances != nullptr) N_VDestroy(absolute_tolerances);
    if (state != nullptr) N_VDestroy(state);
    if (context != nullptr) SUNContext_Free(&context);
  }

  void Check(int flag, const char* call) const {
    if (flag < 0) {
      char* name = ERKStepGetReturnFlagName(flag);
      std::string message = "OdeIntegrator (ARKODE ERKStep): " + std::string(call) +
                            " failed with " + (name != nullptr ? name : std::to_string(flag));
      std::free(name);
      if (!last_error_message.empty()) message += ": " + last_error_message;
      throw OdeIntegrationError(message);
    }
  }

  void FoldCounters() {
    long steps = 0, rhs_evaluations = 0, failures = 0;
    ERKStepGetNumSteps(arkode, &steps);
    ERKStepGetNumRhsEvals(arkode, &rhs_evaluations);
    ERKStepGetNumErrTestFails(arkode, &failures);
    totals.steps += steps;
    totals.rhs_evaluations += rhs_evaluations;
    totals.error_test_failures += failures;
  }
};

ExplicitRungeKutta::ExplicitRungeKutta(int state_size, OdeIntegrator::RightHandSide rhs,
                                       const OdeIntegrator::Options& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.n = state_size;
  impl.rhs = std::move(rhs);
  impl.initial_step_s = options.initial_step_s;
  impl.max_step_s = options.max_step_s;
  if (SUNContext_Create(nullptr, &impl.context) != 0 || impl.context == nullptr) {
    throw OdeIntegrationError("OdeIntegrator: SUNContext_Create failed");
  }
  impl.state = N_VNew_Serial(state_size, impl.context);
  if (impl.state == nullptr) throw OdeIntegrationError("OdeIntegrator: N_VNew_Serial failed");
  N_VConst(0.0, impl.state);
  impl.arkode = ERKStepCreate(SundialsCallbacks::Rhs, 0.0, impl.state, impl.context);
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
  if (options.absolute_tolerances.size() == 0) {
    impl.Check(ERKStepSStolerances(mem, options.relative_tolerance, options.absolute_tolerance),
               "ERKStepSStolerances");
  } else {
    impl.absolute_tolerances = N_VNew_Serial(state_size, impl.context);
    if (impl.absolute_tolerances == nullptr) {
      throw OdeIntegrationError("OdeIntegrator: N_VNew_Serial failed");
    }
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(impl.absolute_tolerances), state_size) =
        options.absolute_tolerances;
    impl.Check(ERKStepSVtolerances(mem, options.relative_tolerance, impl.absolute_tolerances),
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
  impl.FoldCounters();
  std::copy(x, x + impl.n, N_VGetArrayPointer(impl.state));
  impl.last_error_message.clear();
  impl.Check(ERKStepReInit(impl.arkode, SundialsCallbacks::Rhs, t_s, impl.state), "ERKStepReInit");
  impl.t_s = t_s;
  ++impl.totals.restarts;
}

void ExplicitRungeKutta::AdvanceTo(double t_end_s, double* x) {
  Impl& impl = *impl_;
  double* state = N_VGetArrayPointer(impl.state);
  if (t_end_s > impl.t_s) {
    void* mem = impl.arkode;
    impl.last_error_message.clear();
    impl.nonfinite_derivatives = 0;
    // 0 keeps ARKODE's own estimate. A given first step is clamped to the interval by tstop.
    impl.Check(ERKStepSetInitStep(mem, impl.initial_step_s), "ERKStepSetInitStep");
    impl.Check(ERKStepSetStopTime(mem, t_end_s), "ERKStepSetStopTime");
    realtype t_reached = impl.t_s;
    const int flag = ERKStepEvolve(mem, t_end_s, impl.state, &t_reached, ARK_NORMAL);
    if (impl.rhs_exception) std::rethrow_exception(std::exchange(impl.rhs_exception, nullptr));
    if (flag < 0) {
      char* name = ERKStepGetReturnFlagName(flag);
      std::ostringstream out;
      out.precision(17);
      out << "OdeIntegrator::AdvanceTo: ERKStepEvolve failed with "
          << (name != nullptr ? name : std::to_string(flag)) << " at t = " << t_reached
          << " s (integrating from " << impl.t_s << " s to " << t_end_s << " s)";
      std::free(name);
      if (!impl.last_error_message.empty()) out << ": " << impl.last_error_message;
      if (impl.nonfinite_derivatives > 0) {
        out << " (the rhs returned a non-finite derivative " << impl.nonfinite_derivatives
            << " times)";
      }
      throw OdeIntegrationError(out.str());
    }
    impl.t_s = t_end_s;
  }
  std::copy(state, state + impl.n, x);
}

OdeIntegrator::Statistics ExplicitRungeKutta::statistics() const {
  OdeIntegrator::Statistics s = impl_->totals;
  long steps = 0, rhs_evaluations = 0, failures = 0;
  ERKStepGetNumSteps(impl_->arkode, &steps);
  ERKStepGetNumRhsEvals(impl_->arkode, &rhs_evaluations);
  ERKStepGetNumErrTestFails(impl_->arkode, &failures);
  s.steps += steps;
  s.rhs_evaluations += rhs_evaluations;
  s.error_test_failures += failures;
  return s;
}

}  // namespace subfdc::sim
