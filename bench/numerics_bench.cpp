// Cost of the numerical building blocks of the sampled autopilot loop: one 0.125 s
// sample of a 12-state smooth nonlinear system through OdeIntegrator (Restart + AdvanceTo), and one
// DARE solve / LQR design through SLICOT.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "sim/lqr.h"
#include "sim/ode_integrator.h"
#include "sim/riccati.h"
#include "sim/zero_order_hold.h"

namespace subfdc::sim {
namespace {

constexpr double kSample_s = 0.125;

// Six coupled damped pendulums with a slow forcing: smooth, nonlinear, 12 states, of the vehicle's
// time scales (periods of a few seconds).
void Pendulums(double t_s, const double* x, double* xdot) {
  for (int i = 0; i < 6; ++i) {
    const double left = i > 0 ? x[2 * (i - 1)] : 0.0;
    const double right = i < 5 ? x[2 * (i + 1)] : 0.0;
    xdot[2 * i] = x[2 * i + 1];
    xdot[2 * i + 1] = -(1.0 + 0.2 * i) * std::sin(x[2 * i]) - 0.1 * x[2 * i + 1] +
                      0.3 * (left + right - 2.0 * x[2 * i]) + 0.05 * std::cos(t_s);
  }
}

// Args: method (0 Adams, 1 BDF), -log10 of the tolerance, initial step in ms (0 = CVODE's
// estimate).
void BM_RestartAndAdvanceOneSample(benchmark::State& state) {
  OdeIntegrator::Options options;
  options.method =
      state.range(0) == 0 ? OdeIntegrator::Method::kAdams : OdeIntegrator::Method::kBdf;
  options.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  options.absolute_tolerance = options.relative_tolerance;
  options.initial_step_s = 1e-3 * static_cast<double>(state.range(2));
  OdeIntegrator integrator(12, Pendulums, options);
  std::vector<double> x(12);
  for (int i = 0; i < 12; ++i) x[i] = 0.1 * (i + 1);
  double t = 0.0;
  for (auto _ : state) {
    integrator.Restart(t, x.data());
    integrator.AdvanceTo(t + kSample_s, x.data());
    t += kSample_s;
    benchmark::DoNotOptimize(x.data());
  }
  const OdeIntegrator::Statistics stats = integrator.statistics();
  state.counters["steps/sample"] =
      static_cast<double>(stats.steps) / static_cast<double>(stats.restarts);
  state.counters["rhs/sample"] =
      static_cast<double>(stats.rhs_evaluations + stats.jacobian_rhs_evaluations) /
      static_cast<double>(stats.restarts);
}
BENCHMARK(BM_RestartAndAdvanceOneSample)
    ->ArgNames({"bdf", "tol_exp", "h0_ms"})
    ->Args({0, 6, 0})
    ->Args({0, 8, 0})
    ->Args({0, 10, 0})
    ->Args({1, 8, 0})
    ->Args({0, 8, 1})
    ->Unit(benchmark::kMicrosecond);

// The 4-state, 2-input test system of tests/sim/riccati_reference.py, sampled at 0.125 s.
DiscreteStateSpace FourStateSystem() {
  Eigen::MatrixXd A(4, 4), B(4, 2);
  A << 0.0, 1.0, 0.0, 0.0, 0.8, -0.3, 0.1, 0.0, 0.0, 0.0, 0.0, 1.0, 0.05, 0.0, -2.0, -0.4;
  B << 0.0, 0.0, 1.0, 0.2, 0.0, 0.0, -0.3, 1.5;
  return DiscretizeZeroOrderHold(A, B, kSample_s);
}

void BM_SolveDare4x2(benchmark::State& state) {
  const DiscreteStateSpace d = FourStateSystem();
  const Eigen::MatrixXd Q = Eigen::Vector4d(10.0, 1.0, 5.0, 0.5).asDiagonal();
  const Eigen::MatrixXd R = Eigen::Vector2d(0.5, 2.0).asDiagonal();
  for (auto _ : state) {
    benchmark::DoNotOptimize(SolveDiscreteAlgebraicRiccati(d.A, d.B, Q, R));
  }
}
BENCHMARK(BM_SolveDare4x2)->Unit(benchmark::kMicrosecond);

void BM_DesignDiscreteLqr4x2(benchmark::State& state) {
  const DiscreteStateSpace d = FourStateSystem();
  const Eigen::MatrixXd Q = Eigen::Vector4d(10.0, 1.0, 5.0, 0.5).asDiagonal();
  const Eigen::MatrixXd R = Eigen::Vector2d(0.5, 2.0).asDiagonal();
  for (auto _ : state) {
    benchmark::DoNotOptimize(DesignDiscreteLqr(d.A, d.B, Q, R));
  }
}
BENCHMARK(BM_DesignDiscreteLqr4x2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace subfdc::sim

BENCHMARK_MAIN();
