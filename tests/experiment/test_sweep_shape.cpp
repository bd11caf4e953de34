// Which plans are fault-time sweeps (requests equal in every field but their fault times), and
// which apply recovery.

#include <gtest/gtest.h>

#include <cmath>

#include "experiment/sweep_shape.h"

namespace subfdc::experiment {
namespace {

RunRequest JamAt(double time_s) {
  RunRequest r = PaperRunRequest();
  r.scenario.faults = {{sim::FaultKind::kSternPlaneJam, time_s, std::nullopt}};
  return r;
}

TEST(SweepShape, OnlyTheFaultTimesMayDiffer) {
  EXPECT_TRUE(SameExceptFaultTimes(JamAt(100.0), JamAt(250.0)));
  RunRequest other_kind = JamAt(250.0);
  other_kind.scenario.faults[0].kind = sim::FaultKind::kRudderJam;
  EXPECT_FALSE(SameExceptFaultTimes(JamAt(100.0), other_kind));
  RunRequest angle = JamAt(250.0);
  angle.scenario.faults[0].angle_rad = 0.01;
  EXPECT_FALSE(SameExceptFaultTimes(JamAt(100.0), angle));
  RunRequest two_faults = JamAt(250.0);
  two_faults.scenario.faults.push_back(two_faults.scenario.faults[0]);
  EXPECT_FALSE(SameExceptFaultTimes(JamAt(100.0), two_faults));
}

TEST(SweepShape, EveryOtherFieldCounts) {
  // Fields deep in the request, down to one ulp: each must break the sweep's shape.
  const auto differs = [](auto change) {
    RunRequest b = JamAt(300.0);
    change(b);
    return !SameExceptFaultTimes(JamAt(100.0), b);
  };
  EXPECT_TRUE(differs([](RunRequest& r) { r.scenario.recovery.enabled = true; }));
  EXPECT_TRUE(
      differs([](RunRequest& r) { r.scenario.model_mismatch.coefficient_fraction = 0.05; }));
  EXPECT_TRUE(differs([](RunRequest& r) {
    r.scenario.maneuver.depth_m.end_s = std::nextafter(r.scenario.maneuver.depth_m.end_s, 1e9);
  }));
  EXPECT_TRUE(differs(
      [](RunRequest& r) { r.scenario.maneuver.heading_rad.shape = sim::RateShape::kTrapezoid; }));
  EXPECT_TRUE(differs([](RunRequest& r) { r.scenario.integrator.absolute_tolerances.resize(3); }));
  EXPECT_TRUE(
      differs([](RunRequest& r) { r.scenario.surface_limits.max_deflection_rad[1] = 0.3; }));
  EXPECT_TRUE(differs([](RunRequest& r) { r.detector.components = detect::ParallelAnalysis{}; }));
  EXPECT_TRUE(differs([](RunRequest& r) { r.detector.resolution(0) = 1e-3; }));
  EXPECT_TRUE(differs([](RunRequest& r) { r.detector.groups[1].fault_class += "_other"; }));
}

TEST(SweepShape, APlanOfJamsAtSeveralTimesIsASweep) {
  std::vector<PlannedRun> plan;
  for (const double t : {100.0, 50.0, 75.0}) plan.push_back({JamAt(t), {}});
  EXPECT_TRUE(IsFaultTimeSweep(plan));
  plan[1].request.scenario.noise_seed = 7;
  EXPECT_FALSE(IsFaultTimeSweep(plan));
  EXPECT_FALSE(IsFaultTimeSweep({{JamAt(100.0), {}}}));
}

TEST(SweepShape, APlanHasRecoveryWhenAnyOfItsRunsHasIt) {
  std::vector<PlannedRun> plan;
  for (const double t : {100.0, 50.0, 75.0}) plan.push_back({JamAt(t), {}});
  EXPECT_FALSE(PlanHasRecovery(plan));
  plan[1].request.scenario.recovery.enabled = true;  // Neither the first run nor the last.
  EXPECT_TRUE(PlanHasRecovery(plan));
  EXPECT_FALSE(PlanHasRecovery({}));
}

}  // namespace
}  // namespace subfdc::experiment
