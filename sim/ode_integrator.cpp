#include "sim/ode_integrator.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "sim/cvode_backend.h"
#include "sim/explicit_runge_kutta.h"
#include "sim/fixed_step_runge_kutta.h"
#include "sim/integrator_backend.h"

namespace subfdc::sim {
namespace {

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
        << ", must be finite and non-negative (0 = the method's choice)";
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

std::unique_ptr<IntegratorBackend> MakeBackend(int state_size, OdeIntegrator::RightHandSide rhs,
                                               const OdeIntegrator::Options& options) {
  using Method = OdeIntegrator::Method;
  switch (options.method) {
    case Method::kAdams:
    case Method::kBdf:
      return std::make_unique<CvodeBackend>(state_size, std::move(rhs), options);
    case Method::kRungeKutta23:
    case Method::kRungeKutta45:
      return std::make_unique<ExplicitRungeKutta>(state_size, std::move(rhs), options);
    case Method::kFixedStepRk3:
      return std::make_unique<FixedStepRungeKutta>(state_size, std::move(rhs), options);
  }
  throw std::invalid_argument(
      "OdeIntegrator: method = " + std::to_string(static_cast<int>(options.method)) +
      ", must be one of OdeIntegrator::Method");
}

}  // namespace

bool OdeIntegrator::Options::operator==(const Options& o) const {
  return method == o.method && relative_tolerance == o.relative_tolerance &&
         absolute_tolerance == o.absolute_tolerance &&
         absolute_tolerances.size() == o.absolute_tolerances.size() &&
         (absolute_tolerances.size() == 0 || absolute_tolerances == o.absolute_tolerances) &&
         max_steps_per_call == o.max_steps_per_call && max_step_s == o.max_step_s &&
         initial_step_s == o.initial_step_s;
}

OdeIntegrator::Statistics& OdeIntegrator::Statistics::operator+=(const Statistics& other) {
  steps += other.steps;
  rhs_evaluations += other.rhs_evaluations;
  jacobian_rhs_evaluations += other.jacobian_rhs_evaluations;
  jacobian_evaluations += other.jacobian_evaluations;
  error_test_failures += other.error_test_failures;
  nonlinear_iterations += other.nonlinear_iterations;
  nonlinear_convergence_failures += other.nonlinear_convergence_failures;
  restarts += other.restarts;
  warnings += other.warnings;
  return *this;
}

OdeIntegrator::OdeIntegrator(int state_size, RightHandSide rhs, Options options)
    : state_size_(state_size) {
  if (state_size < 1) {
    throw std::invalid_argument("OdeIntegrator: state_size = " + std::to_string(state_size) +
                                ", must be >= 1");
  }
  if (!rhs) throw std::invalid_argument("OdeIntegrator: rhs is empty");
  ValidateOptions(state_size, options);
  backend_ = MakeBackend(state_size, std::move(rhs), options);
}

OdeIntegrator::~OdeIntegrator() = default;
OdeIntegrator::OdeIntegrator(OdeIntegrator&&) noexcept = default;
OdeIntegrator& OdeIntegrator::operator=(OdeIntegrator&&) noexcept = default;

void OdeIntegrator::Restart(double t_s, const double* x) {
  if (!std::isfinite(t_s)) {
    std::ostringstream out;
    out << "OdeIntegrator::Restart: t_s = " << t_s << ", must be finite";
    throw std::invalid_argument(out.str());
  }
  for (int i = 0; i < state_size_; ++i) {
    if (!std::isfinite(x[i])) {
      std::ostringstream out;
      out << "OdeIntegrator::Restart: x[" << i << "] = " << x[i] << " at t_s = " << t_s
          << ", every entry must be finite";
      throw std::invalid_argument(out.str());
    }
  }
  backend_->Restart(t_s, x);
  t_s_ = t_s;
  started_ = true;
  failed_ = false;
}

void OdeIntegrator::AdvanceTo(double t_end_s, double* x) {
  if (!started_) {
    throw std::logic_error("OdeIntegrator::AdvanceTo: call Restart first to set t and x");
  }
  if (failed_) {
    throw std::logic_error(
        "OdeIntegrator::AdvanceTo: the last integration failed; call Restart before integrating");
  }
  if (!(std::isfinite(t_end_s) && t_end_s >= t_s_)) {
    std::ostringstream out;
    out.precision(17);
    out << "OdeIntegrator::AdvanceTo: t_end_s = " << t_end_s
        << ", must be finite and not before the current time " << t_s_;
    throw std::invalid_argument(out.str());
  }
  try {
    backend_->AdvanceTo(t_end_s, x);
  } catch (...) {
    failed_ = true;
    throw;
  }
  t_s_ = t_end_s;
}

double OdeIntegrator::time_s() const {
  return t_s_;
}

int OdeIntegrator::state_size() const {
  return state_size_;
}

OdeIntegrator::Statistics OdeIntegrator::statistics() const {
  return backend_->statistics();
}

}  // namespace subfdc::sim
