#pragma once
// Integration of xdot = f(t, x), one interface over three engines (Method), one backend each:
// SUNDIALS CVODE (v6) variable-step, variable-order Adams-Moulton for non-stiff problems and BDF
// for stiff ones (sim/cvode_backend.h); SUNDIALS ARKODE ERKStep adaptive explicit Runge-Kutta
// pairs (sim/explicit_runge_kutta.h); a fixed-step explicit Runge-Kutta formula by Boost.Odeint
// (sim/fixed_step_runge_kutta.h). Built for sampled control: the input is constant within each
// 0.125 s sample, so every sample boundary is a discontinuity at which the caller calls Restart and
// then AdvanceTo the next boundary. OdeIntegrator checks the options and every argument once, then
// hands the call to the backend its Method chose; the engine's objects are created once, and a
// restart re-initialises them (CVodeReInit, ERKStepReInit) or, for the fixed-step formula, only
// sets t and x. Times are in seconds; the state and the rhs are in the caller's units.

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace subfdc::sim {

class IntegratorBackend;

/// The engine failed: a SUNDIALS call (CVODE, ARKODE) returned a failure flag, for instance
/// because the rhs kept returning non-finite derivatives, or the fixed-step formula left a
/// non-finite state or needed more than max_steps_per_call steps. An AdvanceTo message names the
/// call, SUNDIALS' flag and message, the time reached [s] and the interval, and, when the rhs
/// returned non-finite derivatives, how many times and the first t at which it did.
class OdeIntegrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Each integrator owns its backend, and a SUNDIALS backend its own SUNContext and module memory:
/// separate instances may run on separate threads; one instance is not thread-safe. Results are a
/// deterministic function of the sequence of calls. A moved-from integrator may only be destroyed
/// or assigned to.
class OdeIntegrator {
 public:
  /// Writes xdot = f(t_s, x); x and xdot point at state_size doubles. It may throw: the exception
  /// stops the integration and is rethrown, unchanged, from AdvanceTo. A non-finite xdot entry is
  /// reported to SUNDIALS as a recoverable failure (CVODE retries with a smaller step, ERKStep
  /// fails at once); the fixed-step formula fails when the state it reaches is not finite.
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
    /// Largest internal step [s]; 0 sets no bound (kFixedStepRk3: one step per AdvanceTo).
    double max_step_s = 0.0;
    /// First internal step after each Restart [s]; 0 lets CVODE (or ARKODE for the Runge-Kutta
    /// methods) estimate it, which costs rhs calls.
    double initial_step_s = 0.0;

    /// Every field equal; tolerance vectors of different sizes differ (Eigen's == would not
    /// check the sizes).
    bool operator==(const Options& other) const;
  };

  /// Cumulative over the integrator's life (CVODE's and ARKODE's own counters restart at every
  /// ReInit; the backends fold them in before). Counts, no units; fields a method does not have
  /// stay 0 (the Jacobian ones outside kBdf, the nonlinear ones outside CVODE, warnings outside
  /// SUNDIALS).
  struct Statistics {
    long steps = 0;
    long rhs_evaluations = 0;  ///< Excluding those for the difference-quotient Jacobian.
    long jacobian_rhs_evaluations = 0;
    long jacobian_evaluations = 0;
    long error_test_failures = 0;
    long nonlinear_iterations = 0;
    long nonlinear_convergence_failures = 0;
    long restarts = 0;
    long warnings = 0;  ///< SUNDIALS warnings (e.g. t + h == t), silenced but counted.

    /// Adds every field of `other`: the one place that lists them for folding counters.
    Statistics& operator+=(const Statistics& other);
  };

  /// An integrator of state_size states by options.method.
  /// @throws std::invalid_argument for state_size < 1, an empty rhs, or bad options (a method not
  ///   in Method, tolerances not finite and positive, a tolerance vector of the wrong size,
  ///   max_steps_per_call < 1, max_step_s or initial_step_s negative or not finite);
  ///   OdeIntegrationError if SUNDIALS cannot create or configure its objects.
  OdeIntegrator(int state_size, RightHandSide rhs, Options options);
  ~OdeIntegrator();
  OdeIntegrator(OdeIntegrator&&) noexcept;
  OdeIntegrator& operator=(OdeIntegrator&&) noexcept;
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  /// Starts (or restarts, forgetting all step history) the integration at t_s from the state
  /// x[0..state_size): the point of a discontinuity of the rhs. Must precede the first AdvanceTo.
  /// @throws std::invalid_argument if t_s or an entry of x is not finite (nothing changes then);
  ///   OdeIntegrationError if the engine cannot re-initialise.
  void Restart(double t_s, const double* x);

  /// Integrates from the current time to exactly t_end_s [s] (no engine steps beyond it) and
  /// writes x(t_end_s) to x[0..state_size); t_end_s equal to the current time writes the current
  /// state. Successive calls continue smoothly without a restart.
  /// @throws std::logic_error before the first Restart or after a failed AdvanceTo;
  ///   std::invalid_argument if t_end_s is not finite or lies before the current time (the
  ///   integrator stays usable); OdeIntegrationError on an engine failure; whatever the rhs threw.
  ///   After one of the last two, x is unchanged and Restart must come before integrating again.
  void AdvanceTo(double t_end_s, double* x);

  /// Current time [s]: the last Restart or AdvanceTo target.
  double time_s() const;
  int state_size() const;
  Statistics statistics() const;

 private:
  int state_size_ = 0;
  double t_s_ = 0.0;
  bool started_ = false;
  bool failed_ = false;
  std::unique_ptr<IntegratorBackend> backend_;
};

}  // namespace subfdc::sim
