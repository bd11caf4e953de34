#include "sim/ode_integrator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <type_traits>
#include <utility>

#include "sim/explicit_runge_kutta.h"
#include "sim/fixed_step_runge_kutta.h"
#include "sim/sundials_callbacks.h"

namespace subfdc::sim {
namespace {

struct ContextDeleter {
  void operator()(SUNContext context) const { SUNContext_Free(&context); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* memory) const { CVodeFree(&memory); }
};

template <typename Handle, typename Deleter>
using Owned = std::unique_ptr<std::remove_pointer_t<Handle>, Deleter>;

// CVodeGetReturnFlagName hands back a malloc'ed string.
std::string FlagName(long flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "unknown flag " + std::to_string(flag);
  std::free(name);
  return result;
}

void RequirePositiveFinite(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream out;
    out << "OdeIntegrator: " << name << " = " << value << ", must be finite and positive";
    throw std::invalid_argument(out.str());
  }
}

void RequireNonNegativeFinite(double value, const char* name) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    std::ostringstream out;
    out << "OdeIntegrator: " << name << " = " << value
        << ", must be finite and non-negative (0 = CVODE's choice)";
    throw std::invalid_argument(out.str());
  }
}

void ValidateOptions(int state_size, const OdeIntegrator::Options& options) {
  RequirePositiveFinite(options.relative_tolerance, "relative_tolerance");
  if (options.absolute_tolerances.size() == 0) {
    RequirePositiveFinite(options.absolute_tolerance, "absolute_tolerance");
  } else {
    if (options.absolute_tolerances.size() != state_size) {
      throw std::invalid_argument("OdeIntegrator: absolute_tolerances has " +
                                  std::to_string(options.absolute_tolerances.size()) +
                                  " entries, must have state_size = " + std::to_string(state_size) +
                                  " (or none)");
    }
    for (Eigen::Index i = 0; i < options.absolute_tolerances.size(); ++i) {
      const std::string name = "absolute_tolerances(" + std::to_string(i) + ")";
      RequirePositiveFinite(options.absolute_tolerances(i), name.c_str());
    }
  }
  if (options.max_steps_per_call < 1) {
    throw std::invalid_argument("OdeIntegrator: max_steps_per_call = " +
                                std::to_string(options.max_steps_per_call) + ", must be >= 1");
  }
  RequireNonNegativeFinite(options.max_step_s, "max_step_s");
  RequireNonNegativeFinite(options.initial_step_s, "initial_step_s");
}

}  // namespace

struct OdeIntegrator::Impl : SundialsCallbacks {
  // Declaration order is destruction order reversed: CVODE goes first, the context last.
  Owned<SUNContext, ContextDeleter> context;
  Owned<N_Vector, VectorDeleter> state;
  Owned<N_Vector, VectorDeleter> absolute_tolerances;
  Owned<SUNMatrix, MatrixDeleter> jacobian;
  Owned<SUNLinearSolver, LinearSolverDeleter> linear_solver;
  Owned<SUNNonlinearSolver, NonlinearSolverDeleter> nonlinear_solver;
  Owned<void*, CvodeDeleter> cvode;
  Method method = Method::kAdams;
  // Set for the one-step methods (kRungeKutta23/45, kFixedStepRk3), which then replace every
  // CVODE object above.
  std::unique_ptr<IntegratorBackend> one_step;

  double t_s = 0.0;
  bool started = false;
  bool failed = false;  // totals: folded in from CVODE's counters at each ReInit

  void Check(int flag, const char* call) const {
    if (flag < 0) {
      throw OdeIntegrationError("OdeIntegrator: " + std::string(call) + " failed with " +
                                FlagName(flag) +
                                (last_error_message.empty() ? "" : ": " + last_error_message));
    }
  }

  Statistics SinceLastInit() const {
    Statistics s;
    void* mem = cvode.get();
    CVodeGetNumSteps(mem, &s.steps);
    CVodeGetNumRhsEvals(mem, &s.rhs_evaluations);
    CVodeGetNumErrTestFails(mem, &s.error_test_failures);
    CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iterations);
    CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_convergence_failures);
    if (method == Method::kBdf) {
      CVodeGetNumJacEvals(mem, &s.jacobian_evaluations);
      CVodeGetNumLinRhsEvals(mem, &s.jacobian_rhs_evaluations);
    }
    return s;
  }
};

bool OdeIntegrator::Options::operator==(const Options& o) const {
  return method == o.method && relative_tolerance == o.relative_tolerance &&
         absolute_tolerance == o.absolute_tolerance &&
         absolute_tolerances.size() == o.absolute_tolerances.size() &&
         (absolute_tolerances.size() == 0 || absolute_tolerances == o.absolute_tolerances) &&
         max_steps_per_call == o.max_steps_per_call && max_step_s == o.max_step_s &&
         initial_step_s == o.initial_step_s;
}

OdeIntegrator::OdeIntegrator(int state_size, RightHandSide rhs, Options options)
    : impl_(std::make_unique<Impl>()) {
  if (state_size < 1) {
    throw std::invalid_argument("OdeIntegrator: state_size = " + std::to_string(state_size) +
                                ", must be >= 1");
  }
  if (!rhs) throw std::invalid_argument("OdeIntegrator: rhs is empty");
  ValidateOptions(state_size, options);
  Impl& impl = *impl_;
  impl.n = state_size;
  impl.rhs = std::move(rhs);
  impl.method = options.method;
  if (options.method == Method::kRungeKutta23 || options.method == Method::kRungeKutta45) {
    impl.one_step = std::make_unique<ExplicitRungeKutta>(state_size, impl.rhs, options);
    return;
  }
  if (options.method == Method::kFixedStepRk3) {
    impl.one_step = std::make_unique<FixedStepRungeKutta>(state_size, impl.rhs, options);
    return;
  }

  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0 || context == nullptr) {
    throw OdeIntegrationError("OdeIntegrator: SUNContext_Create failed");
  }
  impl.context.reset(context);
  impl.state.reset(N_VNew_Serial(state_size, context));
  if (!impl.state) throw OdeIntegrationError("OdeIntegrator: N_VNew_Serial failed");
  N_VConst(0.0, impl.state.get());
  impl.cvode.reset(CVodeCreate(options.method == Method::kAdams ? CV_ADAMS : CV_BDF, context));
  if (!impl.cvode) throw OdeIntegrationError("OdeIntegrator: CVodeCreate failed");
  void* mem = impl.cvode.get();
  // The handler first, so that no later failure prints to stderr.
  impl.Check(
      CVodeSetErrHandlerFn(mem, SundialsCallbacks::Error, static_cast<SundialsCallbacks*>(&impl)),
      "CVodeSetErrHandlerFn");
  impl.Check(CVodeInit(mem, SundialsCallbacks::Rhs, 0.0, impl.state.get()), "CVodeInit");
  impl.Check(CVodeSetUserData(mem, static_cast<SundialsCallbacks*>(&impl)), "CVodeSetUserData");
  if (options.absolute_tolerances.size() == 0) {
    impl.Check(CVodeSStolerances(mem, options.relative_tolerance, options.absolute_tolerance),
               "CVodeSStolerances");
  } else {
    impl.absolute_tolerances.reset(N_VNew_Serial(state_size, context));
    if (!impl.absolute_tolerances) throw OdeIntegrationError("OdeIntegrator: N_VNew_Serial failed");
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(impl.absolute_tolerances.get()), state_size) =
        options.absolute_tolerances;
    impl.Check(CVodeSVtolerances(mem, options.relative_tolerance, impl.absolute_tolerances.get()),
               "CVodeSVtolerances");
  }
  impl.Check(CVodeSetMaxNumSteps(mem, options.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (options.max_step_s > 0.0) {
    impl.Check(CVodeSetMaxStep(mem, options.max_step_s), "CVodeSetMaxStep");
  }
  if (options.initial_step_s > 0.0) {
    impl.Check(CVodeSetInitStep(mem, options.initial_step_s), "CVodeSetInitStep");
  }
  if (options.method == Method::kAdams) {
    // Non-stiff: functional iteration needs no Jacobian and no linear algebra.
    impl.nonlinear_solver.reset(SUNNonlinSol_FixedPoint(impl.state.get(), 0, context));
    if (!impl.nonlinear_solver)
      throw OdeIntegrationError("OdeIntegrator: SUNNonlinSol_FixedPoint failed");
    impl.Check(CVodeSetNonlinearSolver(mem, impl.nonlinear_solver.get()),
               "CVodeSetNonlinearSolver");
  } else {
    impl.jacobian.reset(SUNDenseMatrix(state_size, state_size, context));
    if (!impl.jacobian) throw OdeIntegrationError("OdeIntegrator: SUNDenseMatrix failed");
    impl.linear_solver.reset(SUNLinSol_Dense(impl.state.get(), impl.jacobian.get(), context));
    if (!impl.linear_solver) throw OdeIntegrationError("OdeIntegrator: SUNLinSol_Dense failed");
    impl.Check(CVodeSetLinearSolver(mem, impl.linear_solver.get(), impl.jacobian.get()),
               "CVodeSetLinearSolver");
  }
}

OdeIntegrator::~OdeIntegrator() = default;
OdeIntegrator::OdeIntegrator(OdeIntegrator&&) noexcept = default;
OdeIntegrator& OdeIntegrator::operator=(OdeIntegrator&&) noexcept = default;

void OdeIntegrator::Restart(double t_s, const double* x) {
  Impl& impl = *impl_;
  if (!std::isfinite(t_s)) {
    std::ostringstream out;
    out << "OdeIntegrator::Restart: t_s = " << t_s << ", must be finite";
    throw std::invalid_argument(out.str());
  }
  for (int i = 0; i < impl.n; ++i) {
    if (!std::isfinite(x[i])) {
      std::ostringstream out;
      out << "OdeIntegrator::Restart: x[" << i << "] = " << x[i] << " at t_s = " << t_s
          << ", every entry must be finite";
      throw std::invalid_argument(out.str());
    }
  }
  if (impl.one_step) {
    impl.one_step->Restart(t_s, x);
    impl.t_s = t_s;
    impl.started = true;
    impl.failed = false;
    return;
  }
  if (impl.started) {
    const Statistics s = impl.SinceLastInit();
    impl.totals.steps += s.steps;
    impl.totals.rhs_evaluations += s.rhs_evaluations;
    impl.totals.jacobian_rhs_evaluations += s.jacobian_rhs_evaluations;
    impl.totals.jacobian_evaluations += s.jacobian_evaluations;
    impl.totals.error_test_failures += s.error_test_failures;
    impl.totals.nonlinear_iterations += s.nonlinear_iterations;
    impl.totals.nonlinear_convergence_failures += s.nonlinear_convergence_failures;
  }
  double* state = N_VGetArrayPointer(impl.state.get());
  std::copy(x, x + impl.n, state);
  impl.last_error_message.clear();
  impl.Check(CVodeReInit(impl.cvode.get(), t_s, impl.state.get()), "CVodeReInit");
  impl.t_s = t_s;
  impl.started = true;
  impl.failed = false;
  ++impl.totals.restarts;
}

void OdeIntegrator::AdvanceTo(double t_end_s, double* x) {
  Impl& impl = *impl_;
  if (!impl.started) {
    throw std::logic_error("OdeIntegrator::AdvanceTo: call Restart first to set t and x");
  }
  if (impl.failed) {
    throw std::logic_error(
        "OdeIntegrator::AdvanceTo: the last integration failed; call Restart before integrating");
  }
  if (!(std::isfinite(t_end_s) && t_end_s >= impl.t_s)) {
    std::ostringstream out;
    out.precision(17);
    out << "OdeIntegrator::AdvanceTo: t_end_s = " << t_end_s
        << ", must be finite and not before the current time " << impl.t_s;
    throw std::invalid_argument(out.str());
  }
  if (impl.one_step) {
    try {
      impl.one_step->AdvanceTo(t_end_s, x);
    } catch (...) {
      impl.failed = true;
      throw;
    }
    impl.t_s = t_end_s;
    return;
  }
  double* state = N_VGetArrayPointer(impl.state.get());
  if (t_end_s > impl.t_s) {
    void* mem = impl.cvode.get();
    impl.last_error_message.clear();
    impl.nonfinite_derivatives = 0;
    impl.Check(CVodeSetStopTime(mem, t_end_s), "CVodeSetStopTime");
    realtype t_reached = impl.t_s;
    const int flag = CVode(mem, t_end_s, impl.state.get(), &t_reached, CV_NORMAL);
    if (impl.rhs_exception) {
      impl.failed = true;
      std::rethrow_exception(std::exchange(impl.rhs_exception, nullptr));
    }
    if (flag < 0) {
      impl.failed = true;
      std::ostringstream out;
      out.precision(17);
      out << "OdeIntegrator::AdvanceTo: CVode failed with " << FlagName(flag)
          << " at t = " << t_reached << " s (integrating from " << impl.t_s << " s to " << t_end_s
          << " s)";
      if (!impl.last_error_message.empty()) out << ": " << impl.last_error_message;
      if (impl.nonfinite_derivatives > 0) {
        out << " (the rhs returned a non-finite derivative " << impl.nonfinite_derivatives
            << " times, first at t = " << impl.first_nonfinite_t_s << " s)";
      }
      throw OdeIntegrationError(out.str());
    }
    impl.t_s = t_end_s;
  }
  std::copy(state, state + impl.n, x);
}

double OdeIntegrator::time_s() const {
  return impl_->t_s;
}

int OdeIntegrator::state_size() const {
  return impl_->n;
}

OdeIntegrator::Statistics OdeIntegrator::statistics() const {
  if (impl_->one_step) return impl_->one_step->statistics();
  Statistics s = impl_->totals;
  if (impl_->started) {
    const Statistics current = impl_->SinceLastInit();
    s.steps += current.steps;
    s.rhs_evaluations += current.rhs_evaluations;
    s.jacobian_rhs_evaluations += current.jacobian_rhs_evaluations;
    s.jacobian_evaluations += current.jacobian_evaluations;
    s.error_test_failures += current.error_test_failures;
    s.nonlinear_iterations += current.nonlinear_iterations;
    s.nonlinear_convergence_failures += current.nonlinear_convergence_failures;
  }
  return s;
}

}  // namespace subfdc::sim
