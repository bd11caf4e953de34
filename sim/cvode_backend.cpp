#include "sim/cvode_backend.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <type_traits>
#include <utility>

#include "sim/sundials_callbacks.h"

namespace subfdc::sim {
namespace {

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

}  // namespace

struct CvodeBackend::Impl : SundialsCallbacks {
  Impl(int state_size, OdeIntegrator::RightHandSide rhs, const OdeIntegrator::Options& options)
      : SundialsCallbacks(state_size, options.absolute_tolerances, std::move(rhs),
                          CVodeGetReturnFlagName),
        bdf(options.method == OdeIntegrator::Method::kBdf) {}

  // Declaration order is destruction order reversed: CVODE goes first, then the solvers; the
  // vectors and the context, in the base, last.
  Owned<SUNMatrix, MatrixDeleter> jacobian;
  Owned<SUNLinearSolver, LinearSolverDeleter> linear_solver;
  Owned<SUNNonlinearSolver, NonlinearSolverDeleter> nonlinear_solver;
  Owned<void*, CvodeDeleter> cvode;
  bool bdf = false;

  // CVODE's counters since the last (Re)Init.
  OdeIntegrator::Statistics SinceLastInit() const {
    OdeIntegrator::Statistics s;
    void* mem = cvode.get();
    CVodeGetNumSteps(mem, &s.steps);
    CVodeGetNumRhsEvals(mem, &s.rhs_evaluations);
    CVodeGetNumErrTestFails(mem, &s.error_test_failures);
    CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iterations);
    CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_convergence_failures);
    if (bdf) {
      CVodeGetNumJacEvals(mem, &s.jacobian_evaluations);
      CVodeGetNumLinRhsEvals(mem, &s.jacobian_rhs_evaluations);
    }
    return s;
  }
};

CvodeBackend::CvodeBackend(int state_size, OdeIntegrator::RightHandSide rhs,
                           const OdeIntegrator::Options& options)
    : impl_(std::make_unique<Impl>(state_size, std::move(rhs), options)) {
  Impl& impl = *impl_;
  SUNContext context = impl.vectors.context();
  N_Vector state = impl.vectors.state();
  impl.cvode.reset(CVodeCreate(impl.bdf ? CV_BDF : CV_ADAMS, context));
  if (!impl.cvode) throw OdeIntegrationError("OdeIntegrator: CVodeCreate failed");
  void* mem = impl.cvode.get();
  // The handler first, so that no later failure prints to stderr.
  impl.Check(
      CVodeSetErrHandlerFn(mem, SundialsCallbacks::Error, static_cast<SundialsCallbacks*>(&impl)),
      "CVodeSetErrHandlerFn");
  impl.Check(CVodeInit(mem, SundialsCallbacks::Rhs, 0.0, state), "CVodeInit");
  impl.Check(CVodeSetUserData(mem, static_cast<SundialsCallbacks*>(&impl)), "CVodeSetUserData");
  if (impl.vectors.absolute_tolerances() == nullptr) {
    impl.Check(CVodeSStolerances(mem, options.relative_tolerance, options.absolute_tolerance),
               "CVodeSStolerances");
  } else {
    impl.Check(
        CVodeSVtolerances(mem, options.relative_tolerance, impl.vectors.absolute_tolerances()),
        "CVodeSVtolerances");
  }
  impl.Check(CVodeSetMaxNumSteps(mem, options.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (options.max_step_s > 0.0) {
    impl.Check(CVodeSetMaxStep(mem, options.max_step_s), "CVodeSetMaxStep");
  }
  if (options.initial_step_s > 0.0) {
    impl.Check(CVodeSetInitStep(mem, options.initial_step_s), "CVodeSetInitStep");
  }
  if (!impl.bdf) {
    // Non-stiff: functional iteration needs no Jacobian and no linear algebra.
    impl.nonlinear_solver.reset(SUNNonlinSol_FixedPoint(state, 0, context));
    if (!impl.nonlinear_solver) {
      throw OdeIntegrationError("OdeIntegrator: SUNNonlinSol_FixedPoint failed");
    }
    impl.Check(CVodeSetNonlinearSolver(mem, impl.nonlinear_solver.get()),
               "CVodeSetNonlinearSolver");
  } else {
    impl.jacobian.reset(SUNDenseMatrix(state_size, state_size, context));
    if (!impl.jacobian) throw OdeIntegrationError("OdeIntegrator: SUNDenseMatrix failed");
    impl.linear_solver.reset(SUNLinSol_Dense(state, impl.jacobian.get(), context));
    if (!impl.linear_solver) throw OdeIntegrationError("OdeIntegrator: SUNLinSol_Dense failed");
    impl.Check(CVodeSetLinearSolver(mem, impl.linear_solver.get(), impl.jacobian.get()),
               "CVodeSetLinearSolver");
  }
}

CvodeBackend::~CvodeBackend() = default;

void CvodeBackend::Restart(double t_s, const double* x) {
  Impl& impl = *impl_;
  void* mem = impl.cvode.get();
  impl.Restart(t_s, x, impl.SinceLastInit(), "CVodeReInit",
               [mem](double t0_s, N_Vector state) { return CVodeReInit(mem, t0_s, state); });
}

void CvodeBackend::AdvanceTo(double t_end_s, double* x) {
  Impl& impl = *impl_;
  void* mem = impl.cvode.get();
  const auto evolve = [&impl, mem](double t_to_s, N_Vector state, realtype* t_reached_s) {
    impl.Check(CVodeSetStopTime(mem, t_to_s), "CVodeSetStopTime");
    return CVode(mem, t_to_s, state, t_reached_s, CV_NORMAL);
  };
  impl.AdvanceTo(t_end_s, x, "CVode", evolve);
}

OdeIntegrator::Statistics CvodeBackend::statistics() const {
  return impl_->Totals(impl_->SinceLastInit());
}

}  // namespace subfdc::sim
