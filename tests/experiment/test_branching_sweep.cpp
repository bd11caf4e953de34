// The branching fast path of fault-time sweeps gives the naive path's records, run by run.

#include <gtest/gtest.h>

#include "experiment/branching_sweep.h"
#include "experiment/campaign.h"
#include "experiment/run_experiment.h"
#include "experiment/sweep_shape.h"

namespace subfdc::experiment {
namespace {

void ExpectSameRecords(const CampaignResult& naive, const CampaignResult& fast) {
  ASSERT_EQ(naive.runs.size(), fast.runs.size());
  int detected = 0;
  for (std::size_t i = 0; i < naive.runs.size(); ++i) {
    const CampaignRun& a = naive.runs[i];
    const CampaignRun& b = fast.runs[i];
    SCOPED_TRACE("run " + std::to_string(i) + ", fault at " + std::to_string(*a.fault_time_s));
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.fault_time_s, b.fault_time_s);
    EXPECT_EQ(a.error, b.error);
    // Exactly equal: the fast path repeats the naive path's arithmetic (see branching_sweep.h).
    EXPECT_EQ(a.record.detection_time_s, b.record.detection_time_s);
    EXPECT_EQ(a.record.detected_class, b.record.detected_class);
    EXPECT_EQ(a.record.outcome, b.record.outcome);
    EXPECT_EQ(a.record.run_end_s, b.record.run_end_s);
    EXPECT_EQ(a.record.expected_class, b.record.expected_class);
    EXPECT_EQ(a.deciding_margins, b.deciding_margins);
    // One margin per group exactly when there is a detection, and the deciding group's is > 0.
    EXPECT_EQ(a.deciding_margins.size(), a.record.detection_time_s ? 2u : 0u);
    if (a.record.detection_time_s) {
      const int group = a.record.detected_class == "stern_plane_jam" ? 0 : 1;
      ASSERT_TRUE(a.deciding_margins[group].has_value());
      EXPECT_GT(*a.deciding_margins[group], 0.0);
    }
    detected += a.record.detection_time_s.has_value();
  }
  EXPECT_GT(detected, 0);  // The comparison covers detections, not only misses.
  EXPECT_EQ(naive.summary.correct, fast.summary.correct);
  EXPECT_EQ(naive.summary.missed, fast.summary.missed);
  EXPECT_EQ(naive.summary.correct_delay.mean_s, fast.summary.correct_delay.mean_s);
}

// Fault times on and between samples (0.125 s) and blocks (17 samples), before the references
// start (10 s) and after the surfaces settle (~600 s).
FaultTimeSweep Irregular(sim::FaultKind kind, double first_s, double step_s,
                         double last_s = 640.0) {
  FaultTimeSweep sweep;
  sweep.kind = kind;
  sweep.first_fault_s = first_s;
  sweep.last_fault_s = last_s;
  sweep.step_s = step_s;
  return sweep;
}

TEST(BranchingSweep, NoiseFreeSweepsGiveTheNaiveRecords) {
  for (const auto& sweep : {Irregular(sim::FaultKind::kSternPlaneJam, 3.0625, 27.1),
                            Irregular(sim::FaultKind::kRudderJam, 50.0, 36.125)}) {
    const auto plan = PlanSweep(PaperRunRequest(), sweep);
    ASSERT_TRUE(IsFaultTimeSweep(plan));
    ExpectSameRecords(RunCampaignNaive(plan), RunBranchingSweep(plan));
  }
}

TEST(BranchingSweep, NoisySweepFromOneSeedGivesTheNaiveRecords) {
  RunRequest base = PaperRunRequest();
  base.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                          0.224 * sim::kFeetToMeters}};
  base.scenario.noise_seed = 7;
  const auto plan = PlanSweep(base, Irregular(sim::FaultKind::kSternPlaneJam, 20.0625, 47.5));
  ASSERT_TRUE(IsFaultTimeSweep(plan));
  ExpectSameRecords(RunCampaignNaive(plan), RunBranchingSweep(plan));
}

// A resolution under which the no-fault real vehicle raises no alarm (checked by the callers), so
// the faulted runs are decided after their faults, on samples of the resumed real loop.
void SetResolution(RunRequest& r) {
  r.detector.resolution(sim::Index(sim::MeasuredVariable::kDepth)) = 0.5 * sim::kFeetToMeters;
  for (const auto v :
       {sim::MeasuredVariable::kPitch, sim::MeasuredVariable::kRoll, sim::MeasuredVariable::kYaw}) {
    r.detector.resolution(sim::Index(v)) = 0.05 * sim::kDegToRad;
  }
}

std::optional<double> NoFaultDetection(const RunRequest& base) {
  RunOptions options;
  options.keep_samples = false;
  options.stop_at_detection = true;
  return RunExperiment(base, options).record.detection_time_s;
}

// How many runs were decided after their fault time.
int DecidedAfterTheFault(const CampaignResult& r) {
  int n = 0;
  for (const auto& run : r.runs) {
    n += run.record.detection_time_s && *run.record.detection_time_s > *run.fault_time_s;
  }
  return n;
}

TEST(BranchingSweep, SweepWithBiasedQuantizedSensorsGivesTheNaiveRecords) {
  RunRequest base = PaperRunRequest();
  base.scenario.maneuver.duration_s = 400.0;
  base.scenario.noise = {
      {sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform, 0.2 * sim::kFeetToMeters,
       0.01 * sim::kFeetToMeters, 0.05 * sim::kFeetToMeters},
      {sim::MeasuredVariable::kYaw, sim::NoiseDistribution::kGaussian, 1e-4, 1e-5, 1e-4}};
  base.scenario.noise_seed = 3;
  SetResolution(base);
  EXPECT_FALSE(NoFaultDetection(base));
  const auto plan = PlanSweep(base, Irregular(sim::FaultKind::kRudderJam, 40.0625, 61.0, 390.0));
  ASSERT_TRUE(IsFaultTimeSweep(plan));
  const CampaignResult naive = RunCampaignNaive(plan);
  ExpectSameRecords(naive, RunBranchingSweep(plan));
  EXPECT_GT(DecidedAfterTheFault(naive), 0);
}

TEST(BranchingSweep, SweepOnAMismatchedRealVehicleGivesTheNaiveRecords) {
  RunRequest base = PaperRunRequest();
  base.scenario.maneuver.duration_s = 400.0;
  base.scenario.noise_seed = 4;  // The mismatch's seed derives from it.
  SetResolution(base);
  RunRequest nominal = base;
  base.scenario.model_mismatch.coefficient_fraction = 0.1;
  base.scenario.model_mismatch.weight_offset_fraction = 5e-4;
  EXPECT_FALSE(NoFaultDetection(base));
  const auto sweep = Irregular(sim::FaultKind::kSternPlaneJam, 30.0625, 58.5, 390.0);
  const auto plan = PlanSweep(base, sweep);
  ASSERT_TRUE(IsFaultTimeSweep(plan));
  const CampaignResult naive = RunCampaignNaive(plan);
  ExpectSameRecords(naive, RunBranchingSweep(plan));
  EXPECT_GT(DecidedAfterTheFault(naive), 0);
  // The mismatch moves the decisions, so a sweep that flew the nominal vehicle after the fault
  // would not match.
  const CampaignResult on_nominal = RunCampaignNaive(PlanSweep(nominal, sweep));
  int moved = 0;
  for (std::size_t i = 0; i < naive.runs.size(); ++i) {
    moved += naive.runs[i].record.detection_time_s != on_nominal.runs[i].record.detection_time_s;
  }
  EXPECT_GT(moved, 0);
}

TEST(BranchingSweep, JamAtAGivenAngleGivesTheNaiveRecords) {
  RunRequest base = PaperRunRequest();
  base.scenario.maneuver.duration_s = 300.0;
  auto plan = PlanSweep(base, Irregular(sim::FaultKind::kRudderJam, 30.1, 45.0, 290.0));
  for (auto& p : plan) p.request.scenario.faults.front().angle_rad = 1.0 * sim::kDegToRad;
  ASSERT_TRUE(IsFaultTimeSweep(plan));
  ExpectSameRecords(RunCampaignNaive(plan), RunBranchingSweep(plan));
}

TEST(BranchingSweep, RunCampaignBranchesOnlyFaultTimeSweeps) {
  const RunRequest base = PaperRunRequest();
  EXPECT_TRUE(IsFaultTimeSweep(PlanSweep(base, FaultTimeSweep{})));
  EXPECT_FALSE(IsFaultTimeSweep(PlanParameterStudy(base, ParameterStudy{})));
  RunRequest noisy = base;
  noisy.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform, 0.05}};
  EXPECT_FALSE(IsFaultTimeSweep(PlanNoiseStudy(noisy, NoiseStudy{})));

  auto plan = PlanSweep(base, Irregular(sim::FaultKind::kSternPlaneJam, 100.0, 200.0));
  plan.back().request.detector.alpha = 0.01;  // One run differs in more than its fault time.
  EXPECT_FALSE(IsFaultTimeSweep(plan));
  plan.back().request.detector.alpha = base.detector.alpha;
  plan.back().request.scenario.integrator.relative_tolerance *= 2.0;
  EXPECT_FALSE(IsFaultTimeSweep(plan));
  plan.back().request.scenario.integrator = base.scenario.integrator;
  plan.back().request.scenario.faults.front().kind = sim::FaultKind::kRudderJam;
  EXPECT_FALSE(IsFaultTimeSweep(plan));
  EXPECT_THROW(RunBranchingSweep(plan), std::invalid_argument);
  // RunCampaign falls back to the naive path for it, with the same records as naive.
  ExpectSameRecords(RunCampaignNaive(plan), RunCampaign(plan));
}

TEST(BranchingSweep, CancelledSweepKeepsOnlyFinishedRuns) {
  std::atomic<bool> cancel{true};
  CampaignOptions options;
  options.cancel = &cancel;
  const auto plan =
      PlanSweep(PaperRunRequest(), Irregular(sim::FaultKind::kRudderJam, 100.0, 100.0));
  const CampaignResult r = RunBranchingSweep(plan, options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_TRUE(r.runs.empty());
  EXPECT_EQ(r.planned_runs, plan.size());
}

}  // namespace
}  // namespace subfdc::experiment
