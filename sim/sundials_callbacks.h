#pragma once
// What the two SUNDIALS backends of OdeIntegrator share (CVODE in sim/cvode_backend.cpp, ARKODE's
// ERKStep in sim/explicit_runge_kutta.cpp): the context and serial vectors they own, the callbacks
// SUNDIALS calls back into (the right-hand side and the error handler), the steps of a restart and
// of an advance around the module's own calls, and the one check of a SUNDIALS return flag with
// its one failure message, so that both backends report a failure alike. Internal to sim/.
//
// A C++ exception must not unwind through SUNDIALS' C frames, so the rhs parks it and reports an
// unrecoverable failure (CheckAdvance rethrows it); a non-finite derivative is a recoverable
// failure (CVODE retries with a smaller step, ERKStep gives up at once) and is counted, with the
// time of the first, for the failure message.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>

#include <Eigen/Dense>
#include <algorithm>
#include <exception>
#include <memory>
#include <string>
#include <type_traits>

#include "sim/ode_integrator.h"

namespace subfdc::sim {

/// A SUNDIALS context, the state vector of state_size entries (zero until the first Restart) and,
/// when Options::absolute_tolerances is non-empty, those tolerances as a vector. A backend frees
/// its module's memory before these (declare them before it, or free it in its destructor).
class SundialsVectors {
 public:
  /// @throws OdeIntegrationError if SUNDIALS cannot create the context or a vector.
  SundialsVectors(int state_size, const Eigen::VectorXd& absolute_tolerances);
  SundialsVectors(const SundialsVectors&) = delete;
  SundialsVectors& operator=(const SundialsVectors&) = delete;

  SUNContext context() const { return context_.get(); }
  N_Vector state() const { return state_.get(); }
  /// Null when the scalar absolute tolerance applies.
  N_Vector absolute_tolerances() const { return absolute_tolerances_.get(); }

 private:
  struct ContextDeleter {
    void operator()(SUNContext context) const;
  };
  struct VectorDeleter {
    void operator()(N_Vector v) const;
  };
  // Declaration order is destruction order reversed: the vectors go before the context.
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> context_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> state_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> absolute_tolerances_;
};

/// The part of a SUNDIALS backend's state that does not depend on the module; a backend's Impl
/// derives from it and passes a pointer to it as the SUNDIALS user data.
struct SundialsCallbacks {
  /// The module's flag-name function (CVodeGetReturnFlagName, ERKStepGetReturnFlagName); the
  /// string it returns is malloc'ed.
  using FlagNameFunction = char* (*)(long flag);

  /// @throws OdeIntegrationError if SUNDIALS cannot create the vectors.
  SundialsCallbacks(int state_size, const Eigen::VectorXd& absolute_tolerances,
                    OdeIntegrator::RightHandSide rhs_function, FlagNameFunction flag_name_function);

  int n = 0;  ///< State size.
  OdeIntegrator::RightHandSide rhs;
  FlagNameFunction flag_name;
  std::exception_ptr rhs_exception;
  long nonfinite_derivatives = 0;  ///< In the current advance.
  double first_nonfinite_t_s = 0.0;
  std::string last_error_message;  ///< SUNDIALS' last error, "module::function: message".
  /// The backend's totals: warnings are counted here, the module's counters folded in.
  OdeIntegrator::Statistics totals;
  /// Freed after the derived backend's module memory (a base outlives its derived part).
  SundialsVectors vectors;
  double t_s = 0.0;  ///< The last Restart or AdvanceTo target.

  /// SUNDIALS' rhs signature (CVRhsFn, ARKRhsFn).
  static int Rhs(realtype t_s, N_Vector x, N_Vector xdot, void* user_data);
  /// SUNDIALS' error handler signature (CVErrHandlerFn, ARKErrHandlerFn): errors keep their
  /// message, warnings are counted.
  static void Error(int error_code, const char* module, const char* function, char* message,
                    void* user_data);

  /// @throws OdeIntegrationError "OdeIntegrator: <call> failed with <flag name>: <SUNDIALS'
  ///   message>" when flag < 0 (a failed set-up or re-initialisation call).
  void Check(int flag, const char* call) const;

  /// A backend's statistics: totals plus since_last_init, the module's counters since its last
  /// (re)initialisation.
  OdeIntegrator::Statistics Totals(const OdeIntegrator::Statistics& since_last_init) const {
    OdeIntegrator::Statistics sum = totals;
    sum += since_last_init;
    return sum;
  }

  /// A backend's Restart at t0_s from x (state_size finite entries): folds since_last_init (the
  /// module's counters, which re-initialising resets) into totals, copies x into the state
  /// vector, then calls reinit(t0_s, state) -> flag, the module's re-initialisation named `call`,
  /// and checks its flag.
  template <typename ReInit>
  void Restart(double t0_s, const double* x, const OdeIntegrator::Statistics& since_last_init,
               const char* call, ReInit reinit) {
    totals += since_last_init;
    std::copy(x, x + n, N_VGetArrayPointer(vectors.state()));
    last_error_message.clear();
    Check(reinit(t0_s, vectors.state()), call);
    t_s = t0_s;
    ++totals.restarts;
  }

  /// A backend's AdvanceTo: if t_end_s lies beyond t_s, calls evolve(t_end_s, state, &t_reached)
  /// -> flag, the module's set-up calls and its evolve call named `call` (CVode, ERKStepEvolve),
  /// and checks the outcome (see CheckAdvance); then writes the state at t_end_s to x.
  template <typename Evolve>
  void AdvanceTo(double t_end_s, double* x, const char* call, Evolve evolve) {
    N_Vector state = vectors.state();
    if (t_end_s > t_s) {
      last_error_message.clear();
      nonfinite_derivatives = 0;
      realtype t_reached = t_s;
      const int flag = evolve(t_end_s, state, &t_reached);
      CheckAdvance(flag, call, t_reached, t_end_s);
      t_s = t_end_s;
    }
    const double* values = N_VGetArrayPointer(state);
    std::copy(values, values + n, x);
  }

 private:
  std::string FlagName(int flag) const;
  /// After the evolve call `call`, which returned flag, having integrated from t_s towards
  /// t_to_s and reached t_reached_s [s]: rethrows, unchanged, what the rhs threw; otherwise, when
  /// flag < 0, throws OdeIntegrationError naming the call, the flag name, t_reached_s, the
  /// interval, SUNDIALS' message and, if the rhs returned non-finite derivatives, how many times
  /// and the first t at which it did. x is not written then.
  void CheckAdvance(int flag, const char* call, double t_reached_s, double t_to_s);
};

}  // namespace subfdc::sim
