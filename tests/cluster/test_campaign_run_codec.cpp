// A campaign's runs as bytes: exactly the runs back, bit for bit, and clear errors for bad bytes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "cluster/campaign_run_codec.h"
#include "experiment/campaign_table.h"
#include "sim/environment.h"

namespace subfdc::cluster {
namespace {

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

void ExpectSameBits(const std::optional<double>& a, const std::optional<double>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_EQ(Bits(*a), Bits(*b));
  }
}

experiment::CampaignRun Unusual() {
  experiment::CampaignRun run;
  run.index = 99999;
  run.fault_kind = sim::FaultKind::kBowPlaneJam;
  run.fault_time_s = 0.1 + 0.2;  // Not a short decimal.
  run.n_var = 0;
  run.n_obsv = 62;
  run.alpha = std::nextafter(0.05, 1.0);
  run.noise_seed = std::numeric_limits<std::uint64_t>::max();
  run.record = detect::MakeRunRecord(run.fault_time_s, "bow_plane_jam", -0.0, "rudder_jam", 1e3);
  run.deciding_margins = {std::nullopt, std::numeric_limits<double>::quiet_NaN(), -1e-300,
                          std::numeric_limits<double>::infinity()};
  run.error = "a, b\nc";
  experiment::RecoveryOutcome& r = run.recovery.emplace();
  r.switch_t_s = 1.0 / 3.0;
  r.controller = "rudder_jam";
  r.frozen_angle_rad = -0.0;
  r.speed_after_m_s = std::nextafter(3.0, 0.0);
  r.from_t_s = 0.1 + 0.2;
  r.peak_depth_error_m = 170.5;
  r.depth_error_before_switch_m = 1e-300;
  r.peak_pitch_rad = 0.07;
  r.peak_roll_rad = 0.02;
  r.peak_heading_error_rad = 3.14;
  r.heading_error_before_switch_rad = 0.0;
  r.final_heading_error_rad = -2.5;
  r.final_depth_error_m = -0.1;
  return run;
}

void ExpectSameRecovery(const std::optional<experiment::RecoveryOutcome>& a,
                        const std::optional<experiment::RecoveryOutcome>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  ExpectSameBits(a->switch_t_s, b->switch_t_s);
  EXPECT_EQ(a->controller, b->controller);
  ExpectSameBits(a->frozen_angle_rad, b->frozen_angle_rad);
  for (const auto field :
       {&experiment::RecoveryOutcome::speed_after_m_s, &experiment::RecoveryOutcome::from_t_s,
        &experiment::RecoveryOutcome::peak_depth_error_m,
        &experiment::RecoveryOutcome::depth_error_before_switch_m,
        &experiment::RecoveryOutcome::peak_pitch_rad, &experiment::RecoveryOutcome::peak_roll_rad,
        &experiment::RecoveryOutcome::peak_heading_error_rad,
        &experiment::RecoveryOutcome::heading_error_before_switch_rad,
        &experiment::RecoveryOutcome::final_heading_error_rad,
        &experiment::RecoveryOutcome::final_depth_error_m}) {
    EXPECT_EQ(Bits((*a).*field), Bits((*b).*field));
  }
  ExpectSameBits(a->return_within_band_s, b->return_within_band_s);
}

TEST(CampaignRunCodec, UnusualValuesComeBackBitForBit) {
  experiment::CampaignRun none;  // No fault, no seed, no detection, no margins.
  none.record = detect::MakeRunRecord(std::nullopt, "", std::nullopt, "", 1000.0);
  const std::vector<experiment::CampaignRun> runs = {Unusual(), none};
  const auto back = DecodeCampaignRuns(EncodeCampaignRuns(runs));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& a = runs[i];
    const auto& b = back[i];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.fault_kind, b.fault_kind);
    ExpectSameBits(a.fault_time_s, b.fault_time_s);
    EXPECT_EQ(a.n_var, b.n_var);
    EXPECT_EQ(a.n_obsv, b.n_obsv);
    EXPECT_EQ(Bits(a.alpha), Bits(b.alpha));
    EXPECT_EQ(a.noise_seed, b.noise_seed);
    ExpectSameBits(a.record.fault_time_s, b.record.fault_time_s);
    EXPECT_EQ(a.record.expected_class, b.record.expected_class);
    ExpectSameBits(a.record.detection_time_s, b.record.detection_time_s);
    EXPECT_EQ(a.record.detected_class, b.record.detected_class);
    EXPECT_EQ(Bits(a.record.run_end_s), Bits(b.record.run_end_s));
    EXPECT_EQ(a.record.outcome, b.record.outcome);
    ASSERT_EQ(a.deciding_margins.size(), b.deciding_margins.size());
    for (std::size_t m = 0; m < a.deciding_margins.size(); ++m) {
      ExpectSameBits(a.deciding_margins[m], b.deciding_margins[m]);
    }
    EXPECT_EQ(a.error, b.error);
    ExpectSameRecovery(a.recovery, b.recovery);
  }
  EXPECT_TRUE(DecodeCampaignRuns(EncodeCampaignRuns({})).empty());
}

TEST(CampaignRunCodec, ANoiseStudysRunsGiveTheSameRecordsCsv) {
  experiment::RunRequest noisy = experiment::PaperRunRequest();
  noisy.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                           0.224 * sim::kFeetToMeters}};
  const auto result = experiment::RunCampaign(experiment::PlanNoiseStudy(noisy, {2, 1, 250.0}));
  experiment::CampaignResult back = result;
  back.runs = DecodeCampaignRuns(EncodeCampaignRuns(result.runs));
  std::ostringstream a, b;
  experiment::WriteCampaignRecordsCsv(a, result.runs);
  experiment::WriteCampaignRecordsCsv(b, back.runs);
  const std::string csv = a.str();
  EXPECT_EQ(csv, b.str());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // The header and six runs.
}

TEST(CampaignRunCodec, BadBytesAreRejectedWithTheirOffset) {
  const std::string bytes = EncodeCampaignRuns({Unusual()});
  for (const std::size_t cut : {std::size_t{0}, std::size_t{5}, bytes.size() - 1}) {
    try {
      DecodeCampaignRuns(std::string_view(bytes).substr(0, cut));
      ADD_FAILURE() << "cut at " << cut;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(DecodeCampaignRuns(bytes + "x"), std::invalid_argument);
  std::string bad_kind = bytes;
  bad_kind[16] = 7;  // After the run count and the index: the fault kind.
  EXPECT_THROW(DecodeCampaignRuns(bad_kind), std::invalid_argument);
  std::string huge_count = bytes;
  huge_count[7] = 1;  // The run count's high byte (little-endian machines).
  EXPECT_THROW(DecodeCampaignRuns(huge_count), std::invalid_argument);
}

TEST(CampaignRunCodec, CalibratedVerdictsComeBackBitForBit) {
  experiment::CampaignRun run = Unusual();
  experiment::MethodVerdict silent;  // No alarm, no diagnosis.
  silent.record = detect::MakeRunRecord(250.0, "rudder_jam", std::nullopt, "", 1000.0);
  experiment::MethodVerdict named;
  named.record = detect::MakeRunRecord(250.0, "rudder_jam", 251.125, "rudder_jam", 1000.0);
  named.alarm_time_s = 250.5;
  experiment::SignatureDiagnosis& d = named.diagnosis.emplace();
  d.kind = sim::FaultKind::kRudderJam;
  d.decision_time_s = 251.125;
  d.by_margin = true;
  d.jam_time_s = 0.1 + 250.2;
  d.jam_angle_rad = -std::numeric_limits<double>::denorm_min();
  d.log_likelihood = -1234.5678;
  d.no_fault_log_likelihood = std::numeric_limits<double>::quiet_NaN();
  d.classes = {{sim::FaultKind::kSternPlaneJam, -2000.25, 250.0, 0.01},
               {sim::FaultKind::kBowPlaneJam, -1e300, 249.875, -0.0}};
  run.residual_verdicts = {silent, named};
  const auto back = DecodeCampaignRuns(EncodeCampaignRuns({run}));
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back[0].residual_verdicts.size(), 2u);
  const auto& s = back[0].residual_verdicts[0];
  EXPECT_FALSE(s.alarm_time_s.has_value());
  EXPECT_FALSE(s.diagnosis.has_value());
  EXPECT_EQ(s.record.outcome, silent.record.outcome);
  const auto& n = back[0].residual_verdicts[1];
  ExpectSameBits(n.alarm_time_s, named.alarm_time_s);
  ExpectSameBits(n.record.detection_time_s, named.record.detection_time_s);
  EXPECT_EQ(n.record.detected_class, "rudder_jam");
  ASSERT_TRUE(n.diagnosis.has_value());
  const auto& b = *n.diagnosis;
  EXPECT_EQ(b.kind, d.kind);
  EXPECT_EQ(b.by_margin, true);
  EXPECT_EQ(Bits(b.decision_time_s), Bits(d.decision_time_s));
  EXPECT_EQ(Bits(b.jam_time_s), Bits(d.jam_time_s));
  EXPECT_EQ(Bits(b.jam_angle_rad), Bits(d.jam_angle_rad));
  EXPECT_EQ(Bits(b.log_likelihood), Bits(d.log_likelihood));
  EXPECT_EQ(Bits(b.no_fault_log_likelihood), Bits(d.no_fault_log_likelihood));
  ASSERT_EQ(b.classes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(b.classes[i].kind, d.classes[i].kind);
    EXPECT_EQ(Bits(b.classes[i].log_likelihood), Bits(d.classes[i].log_likelihood));
    EXPECT_EQ(Bits(b.classes[i].jam_time_s), Bits(d.classes[i].jam_time_s));
    EXPECT_EQ(Bits(b.classes[i].jam_angle_rad), Bits(d.classes[i].jam_angle_rad));
  }
  // Cut inside the last verdict's diagnosis: an error.
  const std::string bytes = EncodeCampaignRuns({run});
  EXPECT_THROW(DecodeCampaignRuns(bytes.substr(0, bytes.size() - 1)), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::cluster
