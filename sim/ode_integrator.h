#pragma once
// Integration of xdot = f(t, x), one interface over three engines (Method): SUNDIALS CVODE (v6)
// variable-step, variable-order Adams-Moulton for non-stiff problems and BDF for stiff ones;
// SUNDIALS ARKODE ERKStep adaptive explicit Runge-Kutta pairs; a fixed-step explicit Runge-Kutta
// formula by Boost.Odeint. Built for sampled control: the input is constant within each 0.125 s
// sample, so every sample boundary is a discontinuity at which the caller calls Restart and then
// AdvanceTo the next boundary. The engine's objects are created once; a restart re-initialises
// them (CVodeReInit, ERKStepReInit) or, for the fixed-step formula, only sets t and x.

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace subfdc::sim {

/// CVODE returned a failure flag, or the right-hand side produced a non-finite derivative that
/// CVODE could not step around. The message holds CVODE's flag name, its own message, and t.
class OdeIntegrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Each integrator owns its own SUNContext and CVODE memory: separate instances may run on
/// separate threads; one instance is not thread-safe. Results are a deterministic function of the
/// sequence of calls. A moved-from integrator may only be destroyed or assigned to.
class OdeIntegrator {
 public:
  /// Writes xdot = f(t_s, x); x and xdot point at state_size doubles. It may throw: the exception
  /// stops the integration and is rethrown, unchanged, from AdvanceTo. A non-finite xdot entry is
  /// reported to CVODE as a recoverable failure (CVODE retries with a smaller step).
  using RightHandSide = std::function<void(double t_s, const double* x, double* xdot)>;

  enum class Method {
    kAdams,  ///< Adams-Moulton orders 1-12, fixed-point corrector: non-stiff, no Jacobian.
    kBdf,    ///< BDF orders 1-5, Newton corrector with a dense difference-quotient Jacobian.
    // One-step methods by ARKODE ERKStep (docs/performance.md compares them with CVODE)
    // (sim/explicit_runge_kutta.h). A restart costs them nothing, which suits a sampled loop
    // restarted at every sample; set initial_step_s to the sample time so that one step can cover
    // a sample.
    // Unlike CVODE, ERKStep does not retry a non-finite derivative: AdvanceTo throws at once.
    kRungeKutta23,  ///< Adaptive explicit Bogacki-Shampine 3(2), 4 stages: non-stiff.
    kRungeKutta45,  ///< Adaptive explicit Dormand-Prince 5(4), 7 stages: non-stiff.
    /// Bogacki-Shampine's third-order formula (the tableau of kRungeKutta23) in equal steps of at
    /// most max_step_s (one step per AdvanceTo when 0), 3 rhs calls each, no error control, by
    /// Boost.Odeint (sim/fixed_step_runge_kutta.h): the cheapest path for a sampled loop whose
    /// sample one step resolves. Tolerances and initial_step_s are ignored.
    kFixedStepRk3,
  };

  struct Options {
    Method method = Method::kAdams;
    double relative_tolerance = 1e-8;
    /// Scalar absolute tolerance, used when absolute_tolerances is empty.
    double absolute_tolerance = 1e-10;
    /// Per-component absolute tolerances (size state_size), in the state's units; overrides the
    /// scalar when non-empty.
    Eigen::VectorXd absolute_tolerances;
    /// Internal steps allowed in one AdvanceTo before it throws (CVODE's default is 500).
    long max_steps_per_call = 100000;
    /// Largest internal step [s]; 0 lets CVODE choose.
    double max_step_s = 0.0;
    /// First internal step after each Restart [s]; 0 lets CVODE (or ARKODE for the Runge-Kutta
    /// methods) estimate it, which costs rhs calls.
    double initial_step_s = 0.0;

    /// Every field equal; tolerance vectors of different sizes differ (Eigen's == would not
    /// check the sizes).
    bool operator==(const Options& other) const;
  };

  /// Cumulative over the integrator's life (CVODE's own counters restart at every ReInit).
  struct Statistics {
    long steps = 0;
    long rhs_evaluations = 0;  ///< Excluding those for the difference-quotient Jacobian.
    long jacobian_rhs_evaluations = 0;
    long jacobian_evaluations = 0;
    long error_test_failures = 0;
    long nonlinear_iterations = 0;
    long nonlinear_convergence_failures = 0;
    long restarts = 0;
    long warnings = 0;  ///< CVODE warnings (e.g. t + h == t), silenced but counted.
  };

  /// @throws std::invalid_argument for state_size < 1, an empty rhs, or bad options (tolerances
  ///   not finite and positive, a tolerance vector of the wrong size, max_steps_per_call < 1,
  ///   max_step_s or initial_step_s negative or not finite).
  OdeIntegrator(int state_size, RightHandSide rhs, Options options);
  ~OdeIntegrator();
  OdeIntegrator(OdeIntegrator&&) noexcept;
  OdeIntegrator& operator=(OdeIntegrator&&) noexcept;
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  /// Starts (or restarts, forgetting all step history) the integration at t_s from the state
  /// x[0..state_size): the point of a discontinuity of the rhs. Must precede the first AdvanceTo.
  /// @throws std::invalid_argument if t_s or an entry of x is not finite.
  void Restart(double t_s, const double* x);

  /// Integrates from the current time to exactly t_end_s (CVODE never steps beyond it) and writes
  /// x(t_end_s) to x[0..state_size). Successive calls continue smoothly without a restart.
  /// @throws std::logic_error before the first Restart; std::invalid_argument if t_end_s is not
  ///   finite or lies before the current time; OdeIntegrationError on a CVODE failure; whatever
  ///   the rhs threw. After a throw, call Restart before integrating again.
  void AdvanceTo(double t_end_s, double* x);

  /// Current time [s]: the last Restart or AdvanceTo target.
  double time_s() const;
  int state_size() const;
  Statistics statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subfdc::sim
