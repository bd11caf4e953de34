// Recovery after the diagnosis on the paper's stern plane jam at 250 s: the switch follows the
// detector's classification, the reconfigured controller at a reduced speed brings the vehicle
// back into the 50 ft band, a wrong class flies the wrong controller, the recovery figures
// agree with the samples they summarize, and a sweep flown with recovery gives each run's
// figures and their summary.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "experiment/campaign.h"
#include "experiment/campaign_table.h"
#include "experiment/residual_detection.h"
#include "experiment/run_experiment.h"

namespace subfdc::experiment {
namespace {

constexpr double kFt = sim::kFeetToMeters;
constexpr double kKn = sim::kKnotsToMetersPerSecond;

RunRequest JamWithRecovery(sim::FaultKind kind, double delay_s,
                           std::optional<double> speed_kn_after = std::nullopt) {
  RunRequest request = PaperRunRequest();
  request.scenario.faults = {{kind, 250.0, std::nullopt}};
  request.scenario.recovery.enabled = true;
  request.scenario.recovery.delay_s = delay_s;
  if (speed_kn_after) request.scenario.recovery.speed_after_m_s = *speed_kn_after * kKn;
  return request;
}

// The same figures computed again from the kept samples.
void ExpectFiguresMatchTheSamples(const RunResult& r) {
  ASSERT_TRUE(r.recovery);
  double peak_depth = 0.0, peak_pitch = 0.0, before_switch = 0.0;
  for (const auto& s : r.samples) {
    if (s.t_s < r.recovery->from_t_s) continue;
    const double depth_error = std::abs(s.real.eta(2) - s.reference(0));
    peak_depth = std::max(peak_depth, depth_error);
    peak_pitch = std::max(peak_pitch, std::abs(s.real.eta(4)));
    if (!r.recovery->switch_t_s || s.t_s < *r.recovery->switch_t_s) {
      before_switch = std::max(before_switch, depth_error);
    }
  }
  EXPECT_NEAR(r.recovery->peak_depth_error_m, peak_depth, 1e-9);
  EXPECT_NEAR(r.recovery->peak_pitch_rad, peak_pitch, 1e-12);
  EXPECT_NEAR(r.recovery->depth_error_before_switch_m, before_switch, 1e-9);
  EXPECT_LE(r.recovery->depth_error_before_switch_m, r.recovery->peak_depth_error_m);
}

TEST(Recovery, SwitchFollowsTheClassificationByTheDelay) {
  const RunResult r = RunExperiment(JamWithRecovery(sim::FaultKind::kSternPlaneJam, 10.0));
  ASSERT_TRUE(r.detection);
  ASSERT_TRUE(r.recovery && r.recovery->switch_t_s);
  EXPECT_GE(*r.recovery->switch_t_s, r.detection->t_s + 10.0);
  EXPECT_LT(*r.recovery->switch_t_s, r.detection->t_s + 10.0 + 0.125);
  EXPECT_EQ(r.recovery->controller, "stern_plane_jam");
  // The controller holds the stern plane at its jam angle: its deflection at the fault.
  EXPECT_EQ(*r.recovery->frozen_angle_rad,
            r.samples[2000].real.applied_rad[sim::Index(sim::Surface::kSternPlane)]);
  ExpectFiguresMatchTheSamples(r);
}

TEST(Recovery, ReducedSpeedBringsTheSternPlaneJamBackIntoTheBand) {
  // Without a switch (the delay outlasts the run) the vehicle dives hundreds of feet below its
  // reference. At 6 kn the bow planes alone can balance the jam within their limit (the
  // linearization: tests/sim/test_reconfigured_autopilot.cpp), so the excursion is cut by over
  // 5x and the vehicle comes back into the 50 ft band and stays there, planes unsaturated.
  const RunResult none = RunExperiment(JamWithRecovery(sim::FaultKind::kSternPlaneJam, 5000.0));
  ASSERT_TRUE(none.recovery);
  EXPECT_FALSE(none.recovery->switch_t_s);
  EXPECT_FALSE(none.recovery->return_within_band_s);
  // Without a switch the whole run is "before the switch".
  EXPECT_EQ(none.recovery->depth_error_before_switch_m, none.recovery->peak_depth_error_m);
  ExpectFiguresMatchTheSamples(none);
  const RunResult slow = RunExperiment(JamWithRecovery(sim::FaultKind::kSternPlaneJam, 0.0, 6.0));
  ASSERT_TRUE(slow.recovery && slow.recovery->switch_t_s);
  EXPECT_LT(5.0 * slow.recovery->peak_depth_error_m, none.recovery->peak_depth_error_m);
  ASSERT_TRUE(slow.recovery->return_within_band_s);
  EXPECT_GT(*slow.recovery->return_within_band_s, 0.0);
  EXPECT_NEAR(slow.recovery->speed_after_m_s, 6.0 * kKn, 1e-9);
  EXPECT_LT(std::abs(slow.recovery->final_depth_error_m), kRecoveryBandM);
  const sim::SurfaceLimits limits;
  const int bow = sim::Index(sim::Surface::kBowPlane);
  EXPECT_LT(std::abs(slow.samples.back().real.applied_rad[bow]), limits.max_deflection_rad[bow]);
  ExpectFiguresMatchTheSamples(slow);
}

TEST(Recovery, AWrongClassFliesTheWrongController) {
  // The paper's detector has no bow plane group: it calls a bow plane jam a rudder jam, and the
  // rudder-jam controller then freezes the healthy rudder, so the vehicle no longer holds its
  // heading; left alone, the planes hold it within a degree.
  const RunResult none = RunExperiment(JamWithRecovery(sim::FaultKind::kBowPlaneJam, 5000.0));
  const RunResult wrong = RunExperiment(JamWithRecovery(sim::FaultKind::kBowPlaneJam, 0.0));
  ASSERT_TRUE(wrong.detection);
  ASSERT_EQ(wrong.detection->fault_class, "rudder_jam");
  ASSERT_TRUE(wrong.recovery);
  EXPECT_EQ(wrong.recovery->controller, "rudder_jam");
  EXPECT_LT(none.recovery->peak_heading_error_rad, 1.0 * sim::kDegToRad);
  EXPECT_GT(wrong.recovery->peak_heading_error_rad, 90.0 * sim::kDegToRad);
}

TEST(Recovery, DisabledRecoveryHasNoSectionAndTheSameSamples) {
  RunRequest plain = PaperRunRequest();
  plain.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  const RunResult a = RunExperiment(plain);
  EXPECT_FALSE(a.recovery);
  RunRequest never = JamWithRecovery(sim::FaultKind::kSternPlaneJam, 5000.0);
  const RunResult b = RunExperiment(never);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].real.eta, b.samples[k].real.eta) << k;
  }
  EXPECT_EQ(a.record.detection_time_s, b.record.detection_time_s);
}

FaultTimeSweep ShortSweep() {
  FaultTimeSweep sweep;
  sweep.kind = sim::FaultKind::kSternPlaneJam;
  sweep.first_fault_s = 100.0;
  sweep.last_fault_s = 140.0;
  sweep.step_s = 20.0;
  return sweep;
}

RunRequest ShortRecoveryRun() {
  RunRequest base = JamWithRecovery(sim::FaultKind::kSternPlaneJam, 0.0, 6.0);
  base.scenario.maneuver.duration_s = 400.0;
  return base;
}

TEST(Recovery, ASweepFliesEveryRunToTheEndWithItsRecoveryFigures) {
  const RunRequest base = ShortRecoveryRun();
  const std::vector<PlannedRun> plan = PlanSweep(base, ShortSweep());
  CampaignOptions options;
  options.threads = 2;
  const CampaignResult result = RunCampaign(plan, options);
  ASSERT_EQ(result.runs.size(), 3u);
  std::vector<RecoveredRun> recovered;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const CampaignRun& run = result.runs[i];
    ASSERT_TRUE(run.error.empty()) << run.error;
    ASSERT_TRUE(run.recovery);
    // The campaign's run is the run on its own: same record, same recovery figures.
    RunOptions alone;
    alone.keep_samples = false;
    const RunResult single = RunExperiment(plan[i].request, alone);
    EXPECT_EQ(run.record.detection_time_s, single.record.detection_time_s);
    EXPECT_EQ(run.record.run_end_s, 400.0);
    EXPECT_EQ(run.recovery->switch_t_s, single.recovery->switch_t_s);
    EXPECT_EQ(run.recovery->peak_depth_error_m, single.recovery->peak_depth_error_m);
    EXPECT_EQ(run.recovery->depth_error_before_switch_m,
              single.recovery->depth_error_before_switch_m);
    EXPECT_EQ(run.recovery->from_t_s, *run.fault_time_s);
    recovered.push_back({&*run.recovery, run.record.expected_class});
  }
  ASSERT_TRUE(result.recovery);
  const RecoverySummary& s = *result.recovery;
  EXPECT_EQ(s.runs, 3);
  EXPECT_EQ(s.switched, 3);
  EXPECT_EQ(s.matching_controller, 3);
  double max_peak = 0.0;
  for (const auto& run : result.runs)
    max_peak = std::max(max_peak, run.recovery->peak_depth_error_m);
  EXPECT_EQ(s.peak_depth_error_m.max, max_peak);
  EXPECT_EQ(s.peak_depth_error_m.count, 3);
  EXPECT_EQ(SummarizeRecovery(recovered).peak_depth_error_m.median, s.peak_depth_error_m.median);

  // The records carry the recovery columns, and a campaign without recovery has none.
  std::ostringstream csv;
  WriteCampaignRecordsCsv(csv, result.runs);
  const std::string header = csv.str().substr(0, csv.str().find('\n'));
  EXPECT_NE(header.find(",switch_t_s,controller,"), std::string::npos) << header;
  EXPECT_NE(csv.str().find(",stern_plane_jam,"), std::string::npos);
  RunRequest plain = base;
  plain.scenario.recovery = {};
  const CampaignResult without = RunCampaign(PlanSweep(plain, ShortSweep()), options);
  EXPECT_FALSE(without.recovery);
  std::ostringstream plain_csv;
  WriteCampaignRecordsCsv(plain_csv, without.runs);
  EXPECT_EQ(plain_csv.str().find("switch_t_s"), std::string::npos);
}

TEST(Recovery, SharesOfARecoverySweepMergeToTheWholeSummary) {
  const std::vector<PlannedRun> plan = PlanSweep(ShortRecoveryRun(), ShortSweep());
  const CampaignResult whole = RunCampaign(plan);
  std::vector<CampaignRun> runs;
  for (const std::vector<std::size_t>& share : {std::vector<std::size_t>{0, 2}, {1}}) {
    CampaignOptions options;
    options.only_runs = share;
    CampaignResult part = RunCampaign(plan, options);
    for (auto& run : part.runs) runs.push_back(std::move(run));
  }
  const CampaignResult merged = MergeCampaignShares(std::move(runs), plan.size());
  ASSERT_TRUE(merged.recovery);
  EXPECT_EQ(merged.recovery->peak_depth_error_m.median, whole.recovery->peak_depth_error_m.median);
  EXPECT_EQ(merged.recovery->return_within_band_s.max, whole.recovery->return_within_band_s.max);
}

TEST(Recovery, ACalibratedCampaignRefusesIt) {
  const Calibration calibration{};  // Refused before any use.
  CampaignOptions options;
  options.calibration = &calibration;
  // The message names the rule, so that another refusal (of the empty calibration) cannot pass
  // for this one.
  try {
    RunCampaign(PlanSweep(ShortRecoveryRun(), ShortSweep()), options);
    ADD_FAILURE() << "a calibrated recovery campaign ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recovery.enabled"), std::string::npos) << e.what();
  }
}

TEST(Spread, MedianP95AndMaxAsNumpysLinearPercentile) {
  // numpy.percentile([4, 1, 3, 2], [50, 95]) = [2.5, 3.85]: the linear rule between order
  // statistics, position 0.95 * (n - 1) = 2.85.
  const Spread s = SpreadOf({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(SpreadOf({}).count, 0);
}

}  // namespace
}  // namespace subfdc::experiment
