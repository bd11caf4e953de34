// OdeIntegrator (SUNDIALS CVODE and ARKODE ERKStep) on problems with closed-form solutions, its
// restart-per-sample use, error propagation and failure messages, statistics, determinism, and bad
// input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "sim/ode_integrator.h"
#include "sim/zero_order_hold.h"
#include "tests/sim/ode_test_problems.h"

namespace subfdc::sim {
namespace {

using Method = OdeIntegrator::Method;

OdeIntegrator::Options Tolerances(Method method, double tolerance) {
  OdeIntegrator::Options options;
  options.method = method;
  options.relative_tolerance = tolerance;
  options.absolute_tolerance = tolerance;
  return options;
}

std::string MethodName(const ::testing::TestParamInfo<Method>& info) {
  switch (info.param) {
    case Method::kAdams:
      return "Adams";
    case Method::kBdf:
      return "Bdf";
    case Method::kRungeKutta23:
      return "RungeKutta23";
    case Method::kRungeKutta45:
      return "RungeKutta45";
    case Method::kFixedStepRk3:  // Not tolerance-controlled: test_fixed_step_runge_kutta.cpp.
      return "FixedStepRk3";
  }
  return "Unknown";
}

class OdeIntegratorTest : public ::testing::TestWithParam<Method> {};

bool IsCvode(Method method) {
  return method == Method::kAdams || method == Method::kBdf;
}

// AdvanceTo(t_end_s) must fail with OdeIntegrationError, print nothing to stderr and leave x as
// it was; returns the message ("" when it did not fail).
std::string AdvanceFailure(OdeIntegrator& integrator, double t_end_s, std::vector<double>& x) {
  const std::vector<double> before = x;
  std::string message;
  ::testing::internal::CaptureStderr();
  try {
    integrator.AdvanceTo(t_end_s, x.data());
    ADD_FAILURE() << "no exception";
  } catch (const OdeIntegrationError& e) {
    message = e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(x, before);  // Nothing written on failure.
  return message;
}

// Integrates from (0, x0) to t_end_s in one AdvanceTo and returns the max-norm error against the
// exact solution at t_end_s.
template <typename Rhs>
double EndError(Method method, double tolerance, Rhs rhs, const Eigen::VectorXd& x0, double t_end_s,
                const Eigen::VectorXd& exact) {
  OdeIntegrator integrator(static_cast<int>(x0.size()), rhs, Tolerances(method, tolerance));
  integrator.Restart(0.0, x0.data());
  Eigen::VectorXd x(x0.size());
  integrator.AdvanceTo(t_end_s, x.data());
  return (x - exact).cwiseAbs().maxCoeff();
}

// The global error of a tolerance-controlled integrator is not bounded by the tolerance (local
// errors accumulate over the steps, and an undamped oscillation keeps its phase error), but it must
// fall as the tolerance does: strictly at each 100x tightening, by at least 1000x over the six
// decades, and to below 1e-6 (the solutions here are of order 1) at the tightest.
void ExpectConvergence(const std::vector<double>& tolerances, const std::vector<double>& errors) {
  for (std::size_t i = 1; i < errors.size(); ++i) {
    EXPECT_LT(errors[i], errors[i - 1]) << "tolerance " << tolerances[i];
  }
  EXPECT_LT(errors.back(), errors.front() / 1000.0);
  EXPECT_LT(errors.back(), 1e-6);
}

const std::vector<double> kTolerances = {1e-4, 1e-6, 1e-8, 1e-10};

// q'' = -w^2 q: q = cos(w t), p = q' = -w sin(w t).
TEST_P(OdeIntegratorTest, HarmonicOscillatorConverges) {
  const double w = 2.0, t_end = 10.0;
  const auto rhs = [w](double, const double* x, double* xdot) {
    xdot[0] = x[1];
    xdot[1] = -w * w * x[0];
  };
  const Eigen::Vector2d exact(std::cos(w * t_end), -w * std::sin(w * t_end));
  std::vector<double> errors;
  for (const double tol : kTolerances) {
    errors.push_back(EndError(GetParam(), tol, rhs, Eigen::Vector2d(1.0, 0.0), t_end, exact));
  }
  ExpectConvergence(kTolerances, errors);
}

// xdot = M x with a non-normal M: x(t) = exp(M t) x0 (Eigen's Pade matrix exponential).
TEST_P(OdeIntegratorTest, LinearSystemMatchesMatrixExponential) {
  Eigen::Matrix3d M;
  M << -0.5, 2.0, 0.0, -1.0, -0.3, 1.5, 0.2, 0.0, -1.2;
  const double t_end = 6.0;
  const auto rhs = [M](double, const double* x, double* xdot) {
    Eigen::Map<Eigen::Vector3d> derivative(xdot);
    derivative = M * Eigen::Map<const Eigen::Vector3d>(x);
  };
  const Eigen::Vector3d x0(1.0, -2.0, 0.5);
  const Eigen::Vector3d exact = (M * t_end).exp() * x0;
  std::vector<double> errors;
  for (const double tol : kTolerances) {
    errors.push_back(EndError(GetParam(), tol, rhs, x0, t_end, exact));
  }
  ExpectConvergence(kTolerances, errors);
}

// Logistic growth x' = r x (1 - x / c): x(t) = c / (1 + (c / x0 - 1) e^{-r t}).
TEST_P(OdeIntegratorTest, LogisticEquationConverges) {
  const double r = 1.5, c = 10.0, x0 = 0.1, t_end = 8.0;
  const auto rhs = [r, c](double, const double* x, double* xdot) {
    xdot[0] = r * x[0] * (1.0 - x[0] / c);
  };
  const Eigen::VectorXd exact =
      Eigen::VectorXd::Constant(1, c / (1.0 + (c / x0 - 1.0) * std::exp(-r * t_end)));
  std::vector<double> errors;
  for (const double tol : kTolerances) {
    errors.push_back(
        EndError(GetParam(), tol, rhs, Eigen::VectorXd::Constant(1, x0), t_end, exact));
  }
  ExpectConvergence(kTolerances, errors);
}

// The sampled-control use: the input is held over each 0.125 s sample, and every sample boundary is
// a Restart. The exact sampled solution of xdot = A x + B u is the zero-order-hold recursion
// (DiscretizeZeroOrderHold, itself checked against scipy). CVODE must also never evaluate the rhs
// beyond the sample's end, where the held input no longer applies.
TEST_P(OdeIntegratorTest, RestartPerSampleMatchesZeroOrderHold) {
  const double dt = 0.125, tolerance = 1e-10;
  const Eigen::Matrix2d A = (Eigen::Matrix2d() << 0.0, 1.0, -4.0, -0.4).finished();
  const Eigen::Vector2d B(0.0, 1.0);
  double u = 0.0, t_latest = 0.0;
  const auto rhs = [&](double t_s, const double* x, double* xdot) {
    t_latest = std::max(t_latest, t_s);
    Eigen::Map<Eigen::Vector2d> derivative(xdot);
    derivative = A * Eigen::Map<const Eigen::Vector2d>(x) + B * u;
  };
  OdeIntegrator integrator(2, rhs, Tolerances(GetParam(), tolerance));
  const DiscreteStateSpace exact = DiscretizeZeroOrderHold(A, B, dt);
  Eigen::Vector2d x(1.0, 0.0), x_exact = x;
  double worst_sample = 0.0, worst_trajectory = 0.0;
  for (int k = 0; k < 160; ++k) {
    const double t = k * dt;
    u = std::sin(0.7 * k);
    const Eigen::Vector2d x_one_sample = exact.A * x + exact.B * u;
    integrator.Restart(t, x.data());
    integrator.AdvanceTo(t + dt, x.data());
    EXPECT_LE(t_latest, t + dt) << "sample " << k;
    x_exact = exact.A * x_exact + exact.B * u;
    worst_sample = std::max(worst_sample, (x - x_one_sample).cwiseAbs().maxCoeff());
    worst_trajectory = std::max(worst_trajectory, (x - x_exact).cwiseAbs().maxCoeff());
  }
  // One sample takes some 20-40 internal steps from a cold (order 1) start, each held to the
  // tolerance: its error must stay within 100 tolerances. Over the 20 s those errors add up while
  // the lightly damped mode (5 s time constant) forgets them: a bound 1e4 times the tolerance.
  EXPECT_LT(worst_sample, 100.0 * tolerance);
  EXPECT_LT(worst_trajectory, 1e4 * tolerance);
  EXPECT_EQ(integrator.statistics().restarts, 160);
  EXPECT_DOUBLE_EQ(integrator.time_s(), 160 * dt);
}

TEST_P(OdeIntegratorTest, SameCallsGiveBitIdenticalResults) {
  OdeIntegrator first(12, ode_problems::Pendulums, Tolerances(GetParam(), 1e-8));
  OdeIntegrator second(12, ode_problems::Pendulums, Tolerances(GetParam(), 1e-8));
  const std::vector<double> a = ode_problems::SampledPendulums(first, 80);
  const std::vector<double> b = ode_problems::SampledPendulums(second, 80);
  const std::vector<double> again =
      ode_problems::SampledPendulums(first, 80);  // Same object, rerun from the start.
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.data(), again.data(), a.size() * sizeof(double)), 0);
}

TEST_P(OdeIntegratorTest, RhsExceptionPropagatesAndRestartRecovers) {
  bool armed = true;
  const auto rhs = [&](double t_s, const double* x, double* xdot) {
    if (armed && t_s > 0.3) throw std::domain_error("model left its envelope");
    xdot[0] = -x[0];
  };
  OdeIntegrator integrator(1, rhs, Tolerances(GetParam(), 1e-8));
  double x = 1.0;
  integrator.Restart(0.0, &x);
  ::testing::internal::CaptureStderr();
  try {
    integrator.AdvanceTo(1.0, &x);
    ADD_FAILURE() << "the rhs exception did not propagate";
  } catch (const std::domain_error& e) {
    EXPECT_STREQ(e.what(), "model left its envelope");
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_THROW(integrator.AdvanceTo(1.0, &x), std::logic_error);
  armed = false;
  x = 1.0;
  integrator.Restart(0.0, &x);
  integrator.AdvanceTo(1.0, &x);
  EXPECT_NEAR(x, std::exp(-1.0), 1e-6);
}

TEST_P(OdeIntegratorTest, NonFiniteDerivativeGivesIntegrationError) {
  const auto rhs = [](double, const double*, double* xdot) {
    xdot[0] = std::numeric_limits<double>::quiet_NaN();
  };
  OdeIntegrator integrator(1, rhs, Tolerances(GetParam(), 1e-8));
  std::vector<double> x = {1.0};
  integrator.Restart(2.0, x.data());
  const std::string message = AdvanceFailure(integrator, 3.0, x);
  // The Runge-Kutta methods report ARKODE's flag (ERKStep does not retry a failed rhs).
  EXPECT_NE(message.find(IsCvode(GetParam()) ? "CV_FIRST_RHSFUNC_ERR" : "ARK_RHSFUNC_FAIL"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("at t = 2"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite derivative"), std::string::npos) << message;
}

// The rhs leaves its domain after t = 0.5: both SUNDIALS backends fail with one message, which
// names the first time the rhs returned a non-finite derivative.
TEST_P(OdeIntegratorTest, FailureMessageNamesTheFirstNonFiniteTime) {
  constexpr double kDomainEnd_s = 0.5;
  double first_nan_t_s = std::numeric_limits<double>::quiet_NaN();
  const auto rhs = [&](double t_s, const double* x, double* xdot) {
    xdot[0] = -x[0];
    if (t_s > kDomainEnd_s) {
      if (std::isnan(first_nan_t_s)) first_nan_t_s = t_s;
      xdot[0] = std::numeric_limits<double>::quiet_NaN();
    }
  };
  OdeIntegrator::Options options = Tolerances(GetParam(), 1e-8);
  // CVODE retries ever smaller steps against t = 0.5 until the step limit: keep that short.
  options.max_steps_per_call = 1000;
  OdeIntegrator integrator(1, rhs, options);
  std::vector<double> x = {1.0};
  integrator.Restart(0.0, x.data());
  const std::string message = AdvanceFailure(integrator, 1.0, x);
  EXPECT_EQ(message.rfind("OdeIntegrator::AdvanceTo: ", 0), 0u) << message;
  EXPECT_NE(message.find("(integrating from 0 s to 1 s)"), std::string::npos) << message;
  const std::string count = "non-finite derivative ";
  const std::size_t count_at = message.find(count);
  ASSERT_NE(count_at, std::string::npos) << message;
  EXPECT_GE(std::stol(message.substr(count_at + count.size())), 1) << message;
  const std::string first = " times, first at t = ";
  const std::size_t first_at = message.find(first);
  ASSERT_NE(first_at, std::string::npos) << message;
  // Printed with 17 digits: the time the rhs saw, to the last bit.
  EXPECT_EQ(std::stod(message.substr(first_at + first.size())), first_nan_t_s) << message;
  EXPECT_GT(first_nan_t_s, kDomainEnd_s);
  EXPECT_LE(first_nan_t_s, 1.0);
  EXPECT_THROW(integrator.AdvanceTo(1.0, x.data()), std::logic_error);
}

TEST_P(OdeIntegratorTest, StepLimitGivesTooMuchWorkWithCvodeMessage) {
  OdeIntegrator::Options options = Tolerances(GetParam(), 1e-10);
  options.max_steps_per_call = 5;
  OdeIntegrator integrator(12, ode_problems::Pendulums, options);
  std::vector<double> x(12, 0.5);
  integrator.Restart(0.0, x.data());
  const std::string message = AdvanceFailure(integrator, 100.0, x);
  EXPECT_NE(message.find(IsCvode(GetParam()) ? "CV_TOO_MUCH_WORK" : "ARK_TOO_MUCH_WORK"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("mxstep"), std::string::npos) << message;  // CVODE's (ARKODE's) text.
}

// Two samples after each other report the sums of the two samples integrated by fresh
// integrators: every restart folds the engine's counters in, none is lost or counted twice.
TEST_P(OdeIntegratorTest, StatisticsAddUpOverRestarts) {
  std::vector<double> x(12, 0.4);
  const std::vector<double> x0 = x;
  OdeIntegrator both(12, ode_problems::Pendulums, Tolerances(GetParam(), 1e-8));
  both.Restart(0.0, x.data());
  both.AdvanceTo(0.5, x.data());
  const std::vector<double> x_half = x;
  both.Restart(0.5, x.data());
  both.AdvanceTo(1.0, x.data());

  OdeIntegrator first(12, ode_problems::Pendulums, Tolerances(GetParam(), 1e-8));
  x = x0;
  first.Restart(0.0, x.data());
  first.AdvanceTo(0.5, x.data());
  OdeIntegrator second(12, ode_problems::Pendulums, Tolerances(GetParam(), 1e-8));
  x = x_half;
  second.Restart(0.5, x.data());
  second.AdvanceTo(1.0, x.data());

  OdeIntegrator::Statistics sum = first.statistics();
  sum += second.statistics();
  const OdeIntegrator::Statistics total = both.statistics();
  EXPECT_GT(first.statistics().steps, 0);
  EXPECT_EQ(total.steps, sum.steps);
  EXPECT_EQ(total.rhs_evaluations, sum.rhs_evaluations);
  EXPECT_EQ(total.jacobian_rhs_evaluations, sum.jacobian_rhs_evaluations);
  EXPECT_EQ(total.jacobian_evaluations, sum.jacobian_evaluations);
  EXPECT_EQ(total.error_test_failures, sum.error_test_failures);
  EXPECT_EQ(total.nonlinear_iterations, sum.nonlinear_iterations);
  EXPECT_EQ(total.nonlinear_convergence_failures, sum.nonlinear_convergence_failures);
  EXPECT_EQ(total.restarts, 2);
  EXPECT_EQ(sum.restarts, 2);
}

TEST_P(OdeIntegratorTest, ContinuesWithoutRestartAndSurvivesAMove) {
  const auto rhs = [](double, const double* x, double* xdot) { xdot[0] = -2.0 * x[0]; };
  OdeIntegrator original(1, rhs, Tolerances(GetParam(), 1e-10));
  double x = 3.0;
  original.Restart(0.0, &x);
  original.AdvanceTo(0.5, &x);
  OdeIntegrator moved = std::move(original);
  moved.AdvanceTo(0.5, &x);  // No time to cover: returns the current state.
  EXPECT_NEAR(x, 3.0 * std::exp(-1.0), 1e-8);
  moved.AdvanceTo(1.5, &x);
  EXPECT_NEAR(x, 3.0 * std::exp(-3.0), 1e-8);
  EXPECT_EQ(moved.statistics().restarts, 1);
}

TEST_P(OdeIntegratorTest, PerComponentAbsoluteTolerances) {
  // Components a million apart in scale, each with a tolerance of its own size.
  const auto rhs = [](double, const double* x, double* xdot) {
    xdot[0] = -x[0];
    xdot[1] = -3.0 * x[1];
  };
  OdeIntegrator::Options options = Tolerances(GetParam(), 1e-9);
  options.absolute_tolerances = Eigen::Vector2d(1e-6, 1e-12);
  OdeIntegrator integrator(2, rhs, options);
  Eigen::Vector2d x(1e3, 1e-3);
  integrator.Restart(0.0, x.data());
  integrator.AdvanceTo(2.0, x.data());
  EXPECT_NEAR(x(0), 1e3 * std::exp(-2.0), 1e-4);
  EXPECT_NEAR(x(1), 1e-3 * std::exp(-6.0), 1e-10);
  options.absolute_tolerances = Eigen::Vector3d(1.0, 1.0, 1.0);
  EXPECT_THROW(OdeIntegrator(2, rhs, options), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Methods, OdeIntegratorTest,
                         // RK 3(2) and 5(4) (ARKODE ERKStep).
                         ::testing::Values(Method::kAdams, Method::kBdf, Method::kRungeKutta23,
                                           Method::kRungeKutta45),
                         MethodName);

// A stiff linear system (eigenvalues -1 and -1e4): BDF with Newton steps over the fast mode,
// Adams with functional iteration is held to h ~ 1e-4 by stability. Both must stay accurate.
TEST(OdeIntegratorStiffTest, BdfTakesFarFewerStepsThanAdams) {
  Eigen::Matrix2d M;
  M << -1.0, 0.0, 1e4 - 1.0, -1e4;
  const auto rhs = [M](double, const double* x, double* xdot) {
    Eigen::Map<Eigen::Vector2d> derivative(xdot);
    derivative = M * Eigen::Map<const Eigen::Vector2d>(x);
  };
  const Eigen::Vector2d x0(1.0, 0.0);
  const Eigen::Vector2d exact = (M * 2.0).exp() * x0;
  long steps[2] = {0, 0};
  for (const Method method : {Method::kAdams, Method::kBdf}) {
    OdeIntegrator integrator(2, rhs, Tolerances(method, 1e-8));
    Eigen::Vector2d x = x0;
    integrator.Restart(0.0, x.data());
    integrator.AdvanceTo(2.0, x.data());
    EXPECT_LT((x - exact).cwiseAbs().maxCoeff(), 1e-6);
    steps[method == Method::kBdf] = integrator.statistics().steps;
    if (method == Method::kBdf) {
      EXPECT_GT(integrator.statistics().jacobian_evaluations, 0);
    } else {
      EXPECT_EQ(integrator.statistics().jacobian_evaluations, 0);
    }
  }
  EXPECT_LT(10 * steps[1], steps[0]) << "Adams " << steps[0] << " steps, BDF " << steps[1];
}

TEST(OdeIntegratorStatisticsTest, PlusEqualsAddsEveryField) {
  OdeIntegrator::Statistics a;
  a.steps = 1;
  a.rhs_evaluations = 2;
  a.jacobian_rhs_evaluations = 3;
  a.jacobian_evaluations = 4;
  a.error_test_failures = 5;
  a.nonlinear_iterations = 6;
  a.nonlinear_convergence_failures = 7;
  a.restarts = 8;
  a.warnings = 9;
  OdeIntegrator::Statistics b = a;
  b += a;
  b += a;
  EXPECT_EQ(b.steps, 3);
  EXPECT_EQ(b.rhs_evaluations, 6);
  EXPECT_EQ(b.jacobian_rhs_evaluations, 9);
  EXPECT_EQ(b.jacobian_evaluations, 12);
  EXPECT_EQ(b.error_test_failures, 15);
  EXPECT_EQ(b.nonlinear_iterations, 18);
  EXPECT_EQ(b.nonlinear_convergence_failures, 21);
  EXPECT_EQ(b.restarts, 24);
  EXPECT_EQ(b.warnings, 27);
}

TEST(OdeIntegratorInputTest, BadArgumentsAreRejected) {
  const auto rhs = [](double, const double*, double* xdot) { xdot[0] = 0.0; };
  OdeIntegrator::Options options;
  EXPECT_THROW(OdeIntegrator(0, rhs, options), std::invalid_argument);
  EXPECT_THROW(OdeIntegrator(1, OdeIntegrator::RightHandSide(), options), std::invalid_argument);
  options.relative_tolerance = -1e-6;
  EXPECT_THROW(OdeIntegrator(1, rhs, options), std::invalid_argument);
  options = {};
  options.absolute_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OdeIntegrator(1, rhs, options), std::invalid_argument);
  options = {};
  options.max_steps_per_call = 0;
  EXPECT_THROW(OdeIntegrator(1, rhs, options), std::invalid_argument);
  options = {};
  options.max_step_s = -0.1;
  EXPECT_THROW(OdeIntegrator(1, rhs, options), std::invalid_argument);
  options = {};
  options.method = static_cast<Method>(99);
  try {
    OdeIntegrator(1, rhs, options);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("method = 99"), std::string::npos) << e.what();
  }
  options = {};
  options.absolute_tolerances = Eigen::VectorXd::Constant(1, 0.0);
  try {
    OdeIntegrator(1, rhs, options);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("absolute_tolerances(0) = 0"), std::string::npos)
        << e.what();
  }

  OdeIntegrator integrator(1, rhs, {});
  double x = 1.0;
  EXPECT_THROW(integrator.AdvanceTo(1.0, &x), std::logic_error);  // Before any Restart.
  double bad = std::numeric_limits<double>::infinity();
  EXPECT_THROW(integrator.Restart(0.0, &bad), std::invalid_argument);
  EXPECT_THROW(integrator.Restart(std::numeric_limits<double>::quiet_NaN(), &x),
               std::invalid_argument);
  integrator.Restart(1.0, &x);
  EXPECT_THROW(integrator.AdvanceTo(0.5, &x), std::invalid_argument);  // Backwards.
  EXPECT_THROW(integrator.AdvanceTo(std::numeric_limits<double>::infinity(), &x),
               std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::sim
