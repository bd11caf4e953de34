// Campaign planning and running: fault-time sweeps, parameter studies, noise studies.

#include <gtest/gtest.h>

#include "experiment/campaign.h"
#include "experiment/parallel_runs.h"
#include "experiment/run_experiment.h"
#include "sim/environment.h"

namespace subfdc::experiment {
namespace {

TEST(FaultTimeSweep, PaperSweepHas2201FaultTimesWithoutAccumulatedRoundOff) {
  const auto times = FaultTimeSweep{}.FaultTimes();
  ASSERT_EQ(times.size(), 2201u);
  EXPECT_EQ(times.front(), 50.0);
  EXPECT_EQ(times.back(), 600.0);
  EXPECT_EQ(times[1000], 300.0);
}

TEST(FaultTimeSweep, BadRangesAreRejected) {
  EXPECT_THROW((FaultTimeSweep{sim::FaultKind::kRudderJam, 50, 40, 1}.FaultTimes()),
               std::invalid_argument);
  EXPECT_THROW((FaultTimeSweep{sim::FaultKind::kRudderJam, 50, 60, 0}.FaultTimes()),
               std::invalid_argument);
  EXPECT_THROW((FaultTimeSweep{sim::FaultKind::kRudderJam, 0, 1e9, 1e-3}.FaultTimes()),
               std::invalid_argument);
}

TEST(Campaign, NoiseFreeSweepsNeverDetectBeforeTheFault) {
  // Basis and real vehicle are identical until the fault, so nothing can be detected earlier.
  for (const auto kind : {sim::FaultKind::kSternPlaneJam, sim::FaultKind::kRudderJam}) {
    const auto result = RunCampaign(PlanSweep(PaperRunRequest(), {kind, 60.0, 580.0, 65.0}));
    ASSERT_EQ(result.runs.size(), 9u);
    for (const auto& run : result.runs) {
      ASSERT_TRUE(run.error.empty()) << run.error;
      EXPECT_NE(run.record.outcome, detect::RunOutcome::kPremature) << *run.fault_time_s;
      ASSERT_TRUE(run.record.detection_time_s.has_value()) << *run.fault_time_s;
      EXPECT_GE(*run.record.detection_time_s, *run.fault_time_s);
      EXPECT_EQ(run.record.detected_class, sim::FaultKindName(kind)) << *run.fault_time_s;
    }
    EXPECT_EQ(result.summary.correct, 9);
  }
}

TEST(Campaign, ResultsDoNotDependOnTheThreadCount) {
  const auto plan =
      PlanSweep(PaperRunRequest(), {sim::FaultKind::kSternPlaneJam, 100.0, 103.0, 0.5});
  const auto one = RunCampaign(plan, {1, {}, nullptr});
  const auto two = RunCampaign(plan, {2, {}, nullptr});
  ASSERT_EQ(one.runs.size(), two.runs.size());
  for (std::size_t i = 0; i < one.runs.size(); ++i) {
    EXPECT_EQ(one.runs[i].record.detection_time_s, two.runs[i].record.detection_time_s);
    EXPECT_EQ(one.runs[i].record.detected_class, two.runs[i].record.detected_class);
  }
}

TEST(Campaign, ParameterStudyCoversTheGrid) {
  const auto plan = PlanParameterStudy(PaperRunRequest(), {});
  ASSERT_EQ(plan.size(), 2u * 7u * 2u);
  EXPECT_EQ(plan.front().run.n_var, 1);
  EXPECT_EQ(plan.front().run.n_obsv, 11);
  EXPECT_EQ(plan.back().run.n_var, 2);
  EXPECT_EQ(plan.back().run.n_obsv, 62);
  EXPECT_EQ(plan.back().run.alpha, 0.01);
}

TEST(Campaign, NoiseStudyNeedsNoiseAndVariesTheSeed) {
  EXPECT_THROW(PlanNoiseStudy(PaperRunRequest(), {}), std::invalid_argument);
  RunRequest noisy = PaperRunRequest();
  noisy.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                           0.224 * sim::kFeetToMeters}};
  const auto plan =
      PlanNoiseStudy(noisy, {2, 5, 250.0, {sim::FaultKind::kRudderJam, std::nullopt}});
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(*plan[0].run.noise_seed, 5u);
  EXPECT_EQ(*plan[3].run.noise_seed, 6u);
  EXPECT_FALSE(plan[1].run.fault_kind.has_value());
  // A mismatch drawn from the noise seed varies with it too; one with its own seed does not.
  RunRequest mismatched = PaperRunRequest();
  mismatched.scenario.model_mismatch.coefficient_fraction = 0.05;
  EXPECT_EQ(PlanNoiseStudy(mismatched, {}).size(), 30u);
  mismatched.scenario.model_mismatch.seed = 3;
  EXPECT_THROW(PlanNoiseStudy(mismatched, {}), std::invalid_argument);
}

// A study and a noise study run one scenario's basis many times, so the naive path reads it
// from one record; every run's record must be the run's made alone, which simulates its basis.
// The paper's scenario has exact sensors (its real vehicle starts from the recorded state at the
// jam), the realistic preset noisy ones (its real vehicle flies from the start).
TEST(Campaign, RunsSharingARecordedBasisAreTheRunsMadeAlone) {
  for (RunRequest base : {PaperRunRequest(), RealisticRunRequest()}) {
    base.scenario.maneuver.duration_s = 400.0;
    ParameterStudy study;
    study.n_obsv_minus_n_var = {10, 30};
    std::vector<PlannedRun> plan = PlanParameterStudy(base, study);
    if (base.scenario.DependsOnNoiseSeed()) {
      for (auto& p : PlanNoiseStudy(base, {4, 11, 120.0})) plan.push_back(std::move(p));
    }
    for (std::size_t i = 0; i < plan.size(); ++i) plan[i].run.index = i;
    CampaignOptions options;
    options.threads = 2;
    const CampaignResult campaign = RunCampaignNaive(plan, options);
    EXPECT_TRUE(campaign.basis_recorded);
    ASSERT_EQ(campaign.runs.size(), plan.size());
    RunOptions alone;
    alone.keep_samples = false;
    alone.stop_at_detection = true;
    std::size_t detected = 0;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const RunResult r = RunExperiment(plan[i].request, alone);
      const CampaignRun& c = campaign.runs[i];
      EXPECT_EQ(c.record.detection_time_s, r.record.detection_time_s) << "run " << i;
      EXPECT_EQ(c.record.detected_class, r.record.detected_class) << "run " << i;
      EXPECT_EQ(c.record.run_end_s, r.record.run_end_s) << "run " << i;
      if (r.detection) {
        ++detected;
        for (const auto& block : r.blocks) {
          if (block.t_end_s == r.detection->t_s) {
            EXPECT_EQ(c.deciding_margins, DecidingMargins(block.groups)) << "run " << i;
          }
        }
      }
    }
    EXPECT_GT(detected, 0u);
    // Without room for a record every run simulates its basis, with the same records.
    options.max_basis_record_bytes = 0;
    const CampaignResult unrecorded = RunCampaignNaive(plan, options);
    EXPECT_FALSE(unrecorded.basis_recorded);
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const CampaignRun& u = unrecorded.runs[i];
      const CampaignRun& c = campaign.runs[i];
      EXPECT_EQ(u.record.detection_time_s, c.record.detection_time_s) << "run " << i;
      EXPECT_EQ(u.record.detected_class, c.record.detected_class) << "run " << i;
      EXPECT_EQ(u.record.run_end_s, c.record.run_end_s) << "run " << i;
      EXPECT_EQ(u.deciding_margins, c.deciding_margins) << "run " << i;
    }
  }
}

TEST(Campaign, CancellationStopsEarlyAndKeepsFinishedRuns) {
  std::atomic<bool> cancel{false};
  CampaignOptions options;
  options.threads = 1;
  options.cancel = &cancel;
  options.on_progress = [&](std::size_t done, std::size_t) {
    if (done == 2) cancel = true;
  };
  const auto result = RunCampaign(
      PlanSweep(PaperRunRequest(), {sim::FaultKind::kRudderJam, 100, 200, 10}), options);
  EXPECT_TRUE(result.cancelled);
  EXPECT_EQ(result.runs.size(), 2u);
  EXPECT_EQ(result.planned_runs, 11u);
}

// Every field of two runs that a campaign's records, summary and figures are made of.
void ExpectSameRun(const CampaignRun& a, const CampaignRun& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.fault_kind, b.fault_kind);
  EXPECT_EQ(a.fault_time_s, b.fault_time_s);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_EQ(a.record.detection_time_s, b.record.detection_time_s) << a.index;
  EXPECT_EQ(a.record.detected_class, b.record.detected_class) << a.index;
  EXPECT_EQ(a.record.run_end_s, b.record.run_end_s) << a.index;
  EXPECT_EQ(a.record.outcome, b.record.outcome) << a.index;
  EXPECT_EQ(a.deciding_margins, b.deciding_margins) << a.index;
  EXPECT_EQ(a.error, b.error);
}

// Runs `plan` in `shares` (each with only_runs) and merges them as a job spread over processes.
CampaignResult RunInShares(const std::vector<PlannedRun>& plan,
                           const std::vector<std::vector<std::size_t>>& shares) {
  std::vector<CampaignRun> runs;
  for (const auto& share : shares) {
    CampaignOptions options;
    options.threads = 2;
    options.only_runs = share;
    const CampaignResult part = RunCampaign(plan, options);
    EXPECT_EQ(part.runs.size(), share.size());
    EXPECT_EQ(part.planned_runs, plan.size());
    EXPECT_FALSE(part.cancelled);
    for (std::size_t i = 0; i < share.size(); ++i) EXPECT_EQ(part.runs[i].index, share[i]);
    runs.insert(runs.end(), part.runs.begin(), part.runs.end());
  }
  return MergeCampaignShares(std::move(runs), plan.size());
}

TEST(Campaign, SharesOfASweepMergeToTheWholeSweep) {
  // The branching fast path, with one share of a single run (not a sweep on its own).
  const auto plan = PlanSweep(PaperRunRequest(), {sim::FaultKind::kSternPlaneJam, 60, 580, 40});
  const auto whole = RunCampaign(plan);
  const auto merged = RunInShares(plan, {{0, 1, 2, 3, 4, 5}, {6}, {7, 9, 11, 13}, {8, 10, 12}});
  ASSERT_EQ(merged.runs.size(), whole.runs.size());
  for (std::size_t i = 0; i < whole.runs.size(); ++i) ExpectSameRun(merged.runs[i], whole.runs[i]);
  EXPECT_EQ(merged.summary.correct, whole.summary.correct);
  EXPECT_EQ(merged.summary.correct_delay.mean_s, whole.summary.correct_delay.mean_s);
  EXPECT_EQ(merged.summary.correct_delay.median_s, whole.summary.correct_delay.median_s);
  EXPECT_FALSE(merged.cancelled);
}

TEST(Campaign, SharesOfANoiseStudyMergeToTheWholeStudy) {
  RunRequest noisy = PaperRunRequest();
  noisy.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                           0.224 * sim::kFeetToMeters}};
  const auto plan = PlanNoiseStudy(noisy, {3, 1, 250.0});
  const auto whole = RunCampaign(plan);
  const auto merged = RunInShares(plan, {{0, 1, 2, 3}, {}, {4, 5, 6, 7, 8}});
  ASSERT_EQ(merged.runs.size(), whole.runs.size());
  for (std::size_t i = 0; i < whole.runs.size(); ++i) ExpectSameRun(merged.runs[i], whole.runs[i]);
  EXPECT_EQ(merged.summary.false_alarm, whole.summary.false_alarm);
  EXPECT_EQ(merged.summary.detected_delay.mean_s, whole.summary.detected_delay.mean_s);
}

TEST(Campaign, AMissingShareIsCancelledAndBadSharesAreRejected) {
  const auto plan = PlanSweep(PaperRunRequest(), {sim::FaultKind::kRudderJam, 100, 200, 50});
  const auto merged = RunInShares(plan, {{0, 2}});
  EXPECT_TRUE(merged.cancelled);
  EXPECT_EQ(merged.runs.size(), 2u);
  CampaignOptions options;
  options.only_runs = std::vector<std::size_t>{1, 0};
  EXPECT_THROW(RunCampaign(plan, options), std::invalid_argument);
  options.only_runs = std::vector<std::size_t>{3};
  EXPECT_THROW(RunCampaign(plan, options), std::invalid_argument);
  const auto once = RunCampaign(plan);
  std::vector<CampaignRun> twice = once.runs;
  twice.push_back(once.runs.front());
  EXPECT_THROW(MergeCampaignShares(twice, plan.size()), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::experiment
