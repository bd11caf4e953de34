// Snapshot and restore of a vehicle loop: resuming gives the uninterrupted samples.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "sim/twin_simulation.h"
#include "sim/vehicle_loop.h"

namespace subfdc::sim {
namespace {

void ExpectResumedEqualsUninterrupted(Scenario scenario, double fault_s) {
  scenario.maneuver.duration_s = 80.0;
  const TwinSimulation twin(scenario);  // Plant and autopilot.
  const std::vector<Fault> faults = {{FaultKind::kSternPlaneJam, fault_s, std::nullopt}};
  VehicleLoop whole(twin.vehicle(), twin.autopilot(), scenario, faults, scenario.noise);
  VehicleLoop no_fault(twin.vehicle(), twin.autopilot(), scenario, {}, scenario.noise);
  VehicleLoop resumed(twin.vehicle(), twin.autopilot(), scenario, {}, scenario.noise);
  const std::size_t branch = 320;  // 40 s, before the fault.
  const double dt = scenario.sample_time_s;
  for (std::size_t k = 0; k < scenario.SampleCount(); ++k) {
    const double t = static_cast<double>(k) * dt;
    const Measurement reference = scenario.maneuver.At(t);
    if (k == branch) resumed.Restore(no_fault.Snapshot(), t, faults);
    const VehicleSample a = whole.Step(t, reference);
    if (k < branch) {
      no_fault.Step(t, reference);
      continue;
    }
    const VehicleSample b = resumed.Step(t, reference);
    ASSERT_EQ(a.measured, b.measured) << t;
    ASSERT_EQ(a.eta, b.eta) << t;
    ASSERT_EQ(a.applied_rad, b.applied_rad) << t;
  }
}

TEST(VehicleLoop, ResumedFromANoFaultSnapshotEqualsTheWholeRun) {
  ExpectResumedEqualsUninterrupted(PaperScenario(), 50.0625);
}

TEST(VehicleLoop, ResumedNoisyLoopReplaysTheSameNoise) {
  Scenario s = PaperScenario();
  s.noise = {{MeasuredVariable::kDepth, NoiseDistribution::kGaussian, 0.05},
             {MeasuredVariable::kYaw, NoiseDistribution::kUniform, 1e-3}};
  s.noise_seed = 99;
  ExpectResumedEqualsUninterrupted(s, 60.0);
}

TEST(VehicleLoop, ResumedLoopWithBiasAndQuantizationEqualsTheWholeRun) {
  Scenario s = PaperScenario();
  s.noise = {{MeasuredVariable::kDepth, NoiseDistribution::kUniform, 0.05, 0.01, 0.1},
             {MeasuredVariable::kPitchRate, NoiseDistribution::kGaussian, 1e-4, 1e-5, 1e-4}};
  s.noise_seed = 17;
  ExpectResumedEqualsUninterrupted(s, 55.5);
}

TEST(VehicleLoop, EveryIntegratorMatchesATightCvodeReference) {
  // The default fixed-step RK3 and the alternatives against CVODE BDF at 1e-11: an independent
  // method.
  Scenario reference = PaperScenario();
  reference.maneuver.duration_s = 200.0;
  reference.integrator.method = OdeIntegrator::Method::kBdf;
  reference.integrator.relative_tolerance = 1e-11;
  reference.integrator.absolute_tolerances *= 1e-4;
  const auto exact = SimulateScenario(reference);
  for (const auto method :
       {OdeIntegrator::Method::kFixedStepRk3, OdeIntegrator::Method::kRungeKutta23,
        OdeIntegrator::Method::kRungeKutta45, OdeIntegrator::Method::kAdams}) {
    Scenario s = reference;
    s.integrator = DefaultIntegratorOptions();
    s.integrator.method = method;
    if (method == OdeIntegrator::Method::kAdams)
      s.integrator.initial_step_s = 0.0;  // Former default.
    const auto samples = SimulateScenario(s);
    ASSERT_EQ(samples.size(), exact.size());
    double depth_error = 0.0, angle_error = 0.0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      depth_error =
          std::max(depth_error, std::abs(samples[k].basis.eta(2) - exact[k].basis.eta(2)));
      angle_error = std::max(
          angle_error,
          (samples[k].basis.eta.tail<3>() - exact[k].basis.eta.tail<3>()).cwiseAbs().maxCoeff());
    }
    // The bounds of IntegrationConvergesToATighterTolerance (README.md, "Integration").
    EXPECT_LT(depth_error, 1e-4) << static_cast<int>(method);
    EXPECT_LT(angle_error, 1e-6) << static_cast<int>(method);
    // The figures of docs/performance.md: --gtest_output=json shows them.
    char figures[96];
    std::snprintf(figures, sizeof figures, "depth %.2e m, angle %.2e rad", depth_error,
                  angle_error);
    RecordProperty("errors_method_" + std::to_string(static_cast<int>(method)), figures);
  }
}

// Why the default takes one fixed step a sample: over the paper's 1000 s maneuver the adaptive
// pair of the same formula, given the sample as its first trial step, accepts that step in
// practically every sample at its default tolerances.
TEST(VehicleLoop, TheAdaptivePairTakesOneStepInPracticallyEverySample) {
  Scenario s = PaperScenario();
  s.integrator.method = OdeIntegrator::Method::kRungeKutta23;
  const TwinSimulation twin(s);
  VehicleLoop loop(twin.vehicle(), twin.autopilot(), s, {}, {});
  for (std::size_t k = 0; k < s.SampleCount(); ++k) {
    const double t = static_cast<double>(k) * s.sample_time_s;
    loop.Step(t, s.maneuver.At(t));
  }
  const auto stats = loop.integrator().statistics();
  EXPECT_EQ(stats.restarts, static_cast<long>(s.SampleCount()));
  EXPECT_LE(stats.steps, stats.restarts + stats.restarts / 100);
  RecordProperty("steps_per_sample", std::to_string(static_cast<double>(stats.steps) /
                                                    static_cast<double>(stats.restarts)));
  RecordProperty("error_test_failures", std::to_string(stats.error_test_failures));
}

}  // namespace
}  // namespace subfdc::sim
