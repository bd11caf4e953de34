// Recovery after the diagnosis on the paper's stern plane jam at 250 s: the switch follows the
// detector's classification, the reconfigured controller at a reduced speed brings the vehicle
// back into the 50 ft band, a wrong class flies the wrong controller, and the recovery figures
// agree with the samples they summarize.

#include <gtest/gtest.h>

#include <cmath>

#include "experiment/campaign.h"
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
  double peak_depth = 0.0, peak_pitch = 0.0;
  for (const auto& s : r.samples) {
    if (s.t_s < r.recovery->from_t_s) continue;
    peak_depth = std::max(peak_depth, std::abs(s.real.eta(2) - s.reference(0)));
    peak_pitch = std::max(peak_pitch, std::abs(s.real.eta(4)));
  }
  EXPECT_NEAR(r.recovery->peak_depth_error_m, peak_depth, 1e-9);
  EXPECT_NEAR(r.recovery->peak_pitch_rad, peak_pitch, 1e-12);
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

TEST(Recovery, CampaignsRejectIt) {
  const RunRequest base = JamWithRecovery(sim::FaultKind::kSternPlaneJam, 0.0);
  FaultTimeSweep sweep;
  sweep.kind = sim::FaultKind::kSternPlaneJam;
  sweep.first_fault_s = 100.0;
  sweep.last_fault_s = 140.0;
  sweep.step_s = 20.0;
  EXPECT_THROW(RunCampaign(PlanSweep(base, sweep)), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::experiment
