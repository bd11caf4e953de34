#include "sim/sundials_callbacks.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

namespace subfdc::sim {

void SundialsVectors::ContextDeleter::operator()(SUNContext context) const {
  SUNContext_Free(&context);
}

void SundialsVectors::VectorDeleter::operator()(N_Vector v) const {
  N_VDestroy(v);
}

SundialsVectors::SundialsVectors(int state_size, const Eigen::VectorXd& absolute_tolerances) {
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0 || context == nullptr) {
    throw OdeIntegrationError("OdeIntegrator: SUNContext_Create failed");
  }
  context_.reset(context);
  state_.reset(N_VNew_Serial(state_size, context));
  if (!state_) throw OdeIntegrationError("OdeIntegrator: N_VNew_Serial failed");
  N_VConst(0.0, state_.get());
  if (absolute_tolerances.size() > 0) {
    absolute_tolerances_.reset(N_VNew_Serial(state_size, context));
    if (!absolute_tolerances_) throw OdeIntegrationError("OdeIntegrator: N_VNew_Serial failed");
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(absolute_tolerances_.get()), state_size) =
        absolute_tolerances;
  }
}

SundialsCallbacks::SundialsCallbacks(int state_size, const Eigen::VectorXd& absolute_tolerances,
                                     OdeIntegrator::RightHandSide rhs_function,
                                     FlagNameFunction flag_name_function)
    : n(state_size),
      rhs(std::move(rhs_function)),
      flag_name(flag_name_function),
      vectors(state_size, absolute_tolerances) {}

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

std::string SundialsCallbacks::FlagName(int flag) const {
  char* name = flag_name(flag);
  std::string result = name != nullptr ? name : "unknown flag " + std::to_string(flag);
  std::free(name);
  return result;
}

void SundialsCallbacks::Check(int flag, const char* call) const {
  if (flag < 0) {
    throw OdeIntegrationError("OdeIntegrator: " + std::string(call) + " failed with " +
                              FlagName(flag) +
                              (last_error_message.empty() ? "" : ": " + last_error_message));
  }
}

void SundialsCallbacks::CheckAdvance(int flag, const char* call, double t_reached_s,
                                     double t_to_s) {
  if (rhs_exception) std::rethrow_exception(std::exchange(rhs_exception, nullptr));
  if (flag >= 0) return;
  std::ostringstream out;
  out.precision(17);
  out << "OdeIntegrator::AdvanceTo: " << call << " failed with " << FlagName(flag)
      << " at t = " << t_reached_s << " s (integrating from " << t_s << " s to " << t_to_s << " s)";
  if (!last_error_message.empty()) out << ": " << last_error_message;
  if (nonfinite_derivatives > 0) {
    out << " (the rhs returned a non-finite derivative " << nonfinite_derivatives
        << " times, first at t = " << first_nonfinite_t_s << " s)";
  }
  throw OdeIntegrationError(out.str());
}

}  // namespace subfdc::sim
