// OdeIntegrator::Method::kFixedStepRk3 (Boost.Odeint, Bogacki-Shampine's third-order formula):
// the step against its closed form, third-order convergence, agreement with the adaptive pair of
// the same tableau (ARKODE) where that accepts one step, determinism, and failures.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "sim/ode_integrator.h"
#include "tests/sim/ode_test_problems.h"

namespace subfdc::sim {
namespace {

using Method = OdeIntegrator::Method;

OdeIntegrator::Options FixedStep(double max_step_s) {
  OdeIntegrator::Options options;
  options.method = Method::kFixedStepRk3;
  options.max_step_s = max_step_s;
  return options;
}

// On x' = lambda x a three-stage third-order explicit Runge-Kutta step multiplies x by the
// Taylor polynomial 1 + z + z^2/2 + z^3/6 of exp(z), z = lambda h (its stability function).
TEST(FixedStepRungeKutta, OneStepIsTheThirdOrderTaylorPolynomialOnALinearEquation) {
  for (const double z : {-2.0, -0.5, 0.1, 1.0}) {
    const double lambda = z / 0.25;
    OdeIntegrator integrator(
        1, [lambda](double, const double* x, double* xdot) { xdot[0] = lambda * x[0]; },
        FixedStep(0.0));
    double x = 3.0;
    integrator.Restart(1.0, &x);
    integrator.AdvanceTo(1.25, &x);
    const double expected = 3.0 * (1.0 + z + z * z / 2.0 + z * z * z / 6.0);
    EXPECT_NEAR(x, expected, 4.0 * std::numeric_limits<double>::epsilon() * std::abs(expected))
        << "z = " << z;
    EXPECT_EQ(integrator.statistics().steps, 1);
    EXPECT_EQ(integrator.statistics().rhs_evaluations, 3);
  }
}

// x' = -2 t x^2, x(0) = 1 (x = 1 / (1 + t^2)): a nonlinear, time-dependent equation, so the
// stage times c_i count. Halving the step divides the global error by 2^3 = 8 (within 10 %).
TEST(FixedStepRungeKutta, ConvergesAtThirdOrder) {
  const auto rhs = [](double t, const double* x, double* xdot) {
    xdot[0] = -2.0 * t * x[0] * x[0];
  };
  std::vector<double> errors;
  for (const double h : {0.1, 0.05, 0.025, 0.0125}) {
    OdeIntegrator integrator(1, rhs, FixedStep(h));
    double x = 1.0;
    integrator.Restart(0.0, &x);
    integrator.AdvanceTo(2.0, &x);
    EXPECT_EQ(integrator.statistics().steps, std::lround(2.0 / h));
    errors.push_back(std::abs(x - 1.0 / 5.0));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(errors[i - 1] / errors[i], 8.0, 0.8) << "step " << i;
  }
}

// A partial interval (a fault inside a sample) is covered by ceil(span / max_step_s) equal steps.
TEST(FixedStepRungeKutta, CoversAnIntervalInEqualStepsOfAtMostMaxStep) {
  std::vector<double> times;
  OdeIntegrator integrator(
      1,
      [&times](double t, const double*, double* xdot) {
        times.push_back(t);
        xdot[0] = 1.0;
      },
      FixedStep(0.125));
  double x = 0.0;
  integrator.Restart(10.0, &x);
  integrator.AdvanceTo(10.3, &x);  // 3 steps of 0.1 s.
  EXPECT_NEAR(x, 0.3, 1e-15);
  ASSERT_EQ(times.size(), 9u);
  EXPECT_DOUBLE_EQ(times[3], 10.1);  // Second step's first stage.
  EXPECT_DOUBLE_EQ(times[8], 10.2 + 0.75 * 0.1);
  EXPECT_EQ(integrator.statistics().steps, 3);
  EXPECT_DOUBLE_EQ(integrator.time_s(), 10.3);
}

// Six coupled damped pendulums sampled at 0.125 s: ARKODE's adaptive Bogacki-Shampine 3(2) with
// the sample as its first trial step and a loose tolerance accepts one step per sample, the same
// formula as the fixed step; the two differ by the order of summation only.
TEST(FixedStepRungeKutta, AgreesWithTheAdaptivePairWhereItTakesOneStep) {
  OdeIntegrator::Options adaptive;
  adaptive.method = Method::kRungeKutta23;
  adaptive.relative_tolerance = 1e-3;
  adaptive.absolute_tolerance = 1e-3;
  adaptive.initial_step_s = 0.125;
  OdeIntegrator reference(12, ode_problems::Pendulums, adaptive);
  OdeIntegrator fixed(12, ode_problems::Pendulums, FixedStep(0.125));
  const std::vector<double> a = ode_problems::SampledPendulums(reference, 160);
  const std::vector<double> b = ode_problems::SampledPendulums(fixed, 160);
  ASSERT_EQ(reference.statistics().steps, 160) << "the reference must take one step a sample";
  EXPECT_EQ(reference.statistics().error_test_failures, 0);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-13);
  EXPECT_EQ(fixed.statistics().rhs_evaluations, 3 * 160);
}

TEST(FixedStepRungeKutta, SameCallsGiveBitIdenticalResults) {
  OdeIntegrator first(12, ode_problems::Pendulums, FixedStep(0.05));
  OdeIntegrator second(12, ode_problems::Pendulums, FixedStep(0.05));
  const std::vector<double> a = ode_problems::SampledPendulums(first, 80);
  const std::vector<double> b = ode_problems::SampledPendulums(second, 80);
  const std::vector<double> again = ode_problems::SampledPendulums(first, 80);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.data(), again.data(), a.size() * sizeof(double)), 0);
}

TEST(FixedStepRungeKutta, NonFiniteStateFailsWithTheTimeAndLeavesXUnchanged) {
  OdeIntegrator integrator(
      1, [](double t, const double* x, double* xdot) { xdot[0] = t > 0.55 ? 1.0 / 0.0 : x[0]; },
      FixedStep(0.1));
  double x = 1.0;
  integrator.Restart(0.0, &x);
  try {
    integrator.AdvanceTo(1.0, &x);
    FAIL() << "expected OdeIntegrationError";
  } catch (const OdeIntegrationError& e) {
    EXPECT_NE(std::string(e.what()).find("t = 0.5"), std::string::npos) << e.what();
  }
  EXPECT_EQ(x, 1.0);
  EXPECT_THROW(integrator.AdvanceTo(1.0, &x), std::logic_error);  // Restart first.
  integrator.Restart(0.0, &x);
  integrator.AdvanceTo(0.5, &x);
  EXPECT_NEAR(x, std::exp(0.5), 1e-4);
}

TEST(FixedStepRungeKutta, TooManyStepsFail) {
  OdeIntegrator::Options options = FixedStep(1e-3);
  options.max_steps_per_call = 100;
  OdeIntegrator integrator(
      1, [](double, const double*, double* xdot) { xdot[0] = 0.0; }, options);
  double x = 0.0;
  integrator.Restart(0.0, &x);
  EXPECT_NO_THROW(integrator.AdvanceTo(0.1, &x));
  EXPECT_THROW(integrator.AdvanceTo(0.3, &x), OdeIntegrationError);
}

}  // namespace
}  // namespace subfdc::sim
