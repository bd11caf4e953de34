#pragma once
// What the SUNDIALS integrators call back into (CVODE in ode_integrator.cpp, ARKODE's ERKStep
// in explicit_runge_kutta.cpp): the right-hand side, and the error handler. A C++ exception must
// not unwind through SUNDIALS' C frames, so the rhs parks it and reports an unrecoverable
// failure (the caller rethrows it); a non-finite derivative is a recoverable failure (the
// integrator retries with a smaller step) and is counted for the error message.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>

#include <exception>
#include <string>

#include "sim/ode_integrator.h"

namespace subfdc::sim {

/// Pass a pointer to this part of an integrator's state as the SUNDIALS user data.
struct SundialsCallbacks {
  int n = 0;  ///< State size.
  OdeIntegrator::RightHandSide rhs;
  std::exception_ptr rhs_exception;
  long nonfinite_derivatives = 0;  ///< In the current advance.
  double first_nonfinite_t_s = 0.0;
  std::string last_error_message;  ///< SUNDIALS' last error, "module::function: message".
  OdeIntegrator::Statistics totals;

  /// SUNDIALS' rhs signature (CVRhsFn, ARKRhsFn).
  static int Rhs(realtype t_s, N_Vector x, N_Vector xdot, void* user_data);
  /// SUNDIALS' error handler signature (CVErrHandlerFn, ARKErrHandlerFn): errors keep their
  /// message, warnings are counted.
  static void Error(int error_code, const char* module, const char* function, char* message,
                    void* user_data);
};

}  // namespace subfdc::sim
