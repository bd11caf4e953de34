#include "sim/sundials_callbacks.h"

#include <cmath>

namespace subfdc::sim {

int SundialsCallbacks::Rhs(realtype t_s, N_Vector x, N_Vector xdot, void* user_data) {
  auto* self = static_cast<SundialsCallbacks*>(user_data);
  try {
    self->rhs(t_s, N_VGetArrayPointer(x), N_VGetArrayPointer(xdot));
  } catch (...) {
    self->rhs_exception = std::current_exception();
    return -1;  // unrecoverable
  }
  const double* derivative = N_VGetArrayPointer(xdot);
  for (int i = 0; i < self->n; ++i) {
    if (!std::isfinite(derivative[i])) {
      if (self->nonfinite_derivatives++ == 0) self->first_nonfinite_t_s = t_s;
      return 1;  // recoverable: a smaller step may stay in the model's domain
    }
  }
  return 0;
}

void SundialsCallbacks::Error(int error_code, const char* module, const char* function,
                              char* message, void* user_data) {
  auto* self = static_cast<SundialsCallbacks*>(user_data);
  if (error_code < 0) {
    self->last_error_message = std::string(module) + "::" + function + ": " + message;
  } else {
    ++self->totals.warnings;
  }
}

}  // namespace subfdc::sim
