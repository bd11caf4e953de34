#include "sim/fixed_step_runge_kutta.h"

#include <boost/fusion/include/make_vector.hpp>
#include <boost/numeric/odeint/stepper/explicit_generic_rk.hpp>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace subfdc::sim {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using BogackiShampine3 = odeint::explicit_generic_rk<3, 3, State, double>;

BogackiShampine3 MakeStepper() {
  const boost::array<double, 1> a1 = {{1.0 / 2.0}};
  const boost::array<double, 2> a2 = {{0.0, 3.0 / 4.0}};
  const BogackiShampine3::coef_a_type a = boost::fusion::make_vector(a1, a2);
  const BogackiShampine3::coef_b_type b = {{2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0}};
  const BogackiShampine3::coef_c_type c = {{0.0, 1.0 / 2.0, 3.0 / 4.0}};
  return BogackiShampine3(a, b, c);
}

}  // namespace

struct FixedStepRungeKutta::Impl {
  OdeIntegrator::RightHandSide rhs;
  double max_step_s = 0.0;
  long max_steps_per_call = 0;
  BogackiShampine3 stepper = MakeStepper();
  State state;
  State next;  // The state during a step; kept so that no step allocates.
  double t_s = 0.0;
  OdeIntegrator::Statistics totals;
};

FixedStepRungeKutta::FixedStepRungeKutta(int state_size, OdeIntegrator::RightHandSide rhs,
                                         const OdeIntegrator::Options& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->rhs = std::move(rhs);
  impl_->max_step_s = options.max_step_s;
  impl_->max_steps_per_call = options.max_steps_per_call;
  impl_->state.assign(static_cast<std::size_t>(state_size), 0.0);
  impl_->next = impl_->state;
}

FixedStepRungeKutta::~FixedStepRungeKutta() = default;

void FixedStepRungeKutta::Restart(double t_s, const double* x) {
  std::copy(x, x + impl_->state.size(), impl_->state.begin());
  impl_->t_s = t_s;
  ++impl_->totals.restarts;
}

void FixedStepRungeKutta::AdvanceTo(double t_end_s, double* x) {
  Impl& impl = *impl_;
  const double span = t_end_s - impl.t_s;
  long steps = 1;
  if (impl.max_step_s > 0.0)
    steps = std::max(1L, static_cast<long>(std::ceil(span / impl.max_step_s)));
  if (steps > impl.max_steps_per_call) {
    std::ostringstream out;
    out.precision(17);
    out << "OdeIntegrator (fixed-step RK3): integrating from " << impl.t_s << " s to " << t_end_s
        << " s takes " << steps << " steps of at most max_step_s = " << impl.max_step_s
        << " s, more than max_steps_per_call = " << impl.max_steps_per_call;
    throw OdeIntegrationError(out.str());
  }
  if (span > 0.0) {
    auto system = [&impl](const State& state, State& derivative, double t) {
      impl.rhs(t, state.data(), derivative.data());
    };
    const double h = span / static_cast<double>(steps);
    State& next = impl.next;
    next = impl.state;
    for (long i = 0; i < steps; ++i) {
      const double t = impl.t_s + static_cast<double>(i) * h;
      impl.stepper.do_step(system, next, t, h);
      ++impl.totals.steps;
      impl.totals.rhs_evaluations += 3;
      for (std::size_t j = 0; j < next.size(); ++j) {
        if (!std::isfinite(next[j])) {
          std::ostringstream out;
          out.precision(17);
          out << "OdeIntegrator (fixed-step RK3): the step from t = " << t << " s of " << h
              << " s gave x[" << j << "] = " << next[j] << " (integrating from " << impl.t_s
              << " s to " << t_end_s << " s)";
          throw OdeIntegrationError(out.str());
        }
      }
    }
    std::swap(impl.state, next);
  }
  impl.t_s = t_end_s;
  std::copy(impl.state.begin(), impl.state.end(), x);
}

OdeIntegrator::Statistics FixedStepRungeKutta::statistics() const {
  return impl_->totals;
}

}  // namespace subfdc::sim
