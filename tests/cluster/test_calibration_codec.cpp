// Calibration runs, calibration fits and evaluation shares as bytes: exactly the values back, bit
// for bit, and clear errors for bad bytes.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "cluster/calibration_codec.h"

namespace subfdc::cluster {
namespace calibration_codec_test {

/// Bit patterns, so that NaN and -0.0 compare as the values they are.
std::vector<std::uint64_t> Bits(const double* x, std::size_t n) {
  std::vector<std::uint64_t> out(n);
  std::memcpy(out.data(), x, n * sizeof(double));
  return out;
}
std::vector<std::uint64_t> Bits(const Eigen::MatrixXd& m) {
  return Bits(m.data(), static_cast<std::size_t>(m.size()));
}
std::vector<std::uint64_t> Bits(const std::vector<double>& v) {
  return Bits(v.data(), v.size());
}

/// A matrix whose entries are not short decimals, with a NaN and a -0.0.
Eigen::MatrixXd Odd(Eigen::Index rows, Eigen::Index cols, double scale) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * std::sqrt(2.0 + i) / 3.0;
  if (m.size() > 1) {
    m.data()[0] = std::numeric_limits<double>::quiet_NaN();
    m.data()[1] = -0.0;
  }
  return m;
}

TEST(CalibrationCodec, RunsComeBackBitForBitInOrder) {
  experiment::CalibrationRunData model;
  model.residual = {Odd(7, 3, 1e-3), Odd(7, 3, -2.5)};
  model.jitter_sum_sq = {0.1 + 0.2, 1e-300, -0.0};
  model.jitter_samples = 7.0;
  experiment::CalibrationRunData threshold;  // Empty residuals, only maxima.
  threshold.maxima = {std::nextafter(5.0, 6.0), std::numeric_limits<double>::infinity()};
  std::string bytes;
  AppendCalibrationRun(bytes, 41, model);
  AppendCalibrationRun(bytes, 99999, threshold);
  std::vector<std::pair<std::size_t, experiment::CalibrationRunData>> back;
  ForEachCalibrationRun(bytes, [&](std::size_t i, experiment::CalibrationRunData&& d) {
    back.emplace_back(i, std::move(d));
  });
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, 41u);
  EXPECT_EQ(back[1].first, 99999u);
  for (int r = 0; r < experiment::kResidualSourceCount; ++r) {
    EXPECT_EQ(back[0].second.residual[r].rows(), 7);
    EXPECT_EQ(back[0].second.residual[r].cols(), 3);
    EXPECT_EQ(Bits(back[0].second.residual[r]), Bits(model.residual[r]));
    EXPECT_EQ(back[1].second.residual[r].size(), 0);
  }
  EXPECT_EQ(Bits(back[0].second.jitter_sum_sq.data(), 3), Bits(model.jitter_sum_sq.data(), 3));
  EXPECT_EQ(back[0].second.jitter_samples, 7.0);
  EXPECT_TRUE(back[0].second.maxima.empty());
  EXPECT_EQ(Bits(back[1].second.maxima), Bits(threshold.maxima));

  for (const std::size_t cut : {std::size_t{3}, std::size_t{20}, bytes.size() - 1}) {
    EXPECT_THROW(ForEachCalibrationRun(bytes.substr(0, cut), [](auto, auto&&) {}),
                 std::invalid_argument)
        << cut;
  }
  std::string huge = bytes;
  huge[8 + 7] = 0x7f;  // The first residual's row count: far beyond the bytes.
  try {
    ForEachCalibrationRun(huge, [](auto, auto&&) {});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("calibration runs at byte"), std::string::npos)
        << e.what();
  }
}

detect::ResidualWhitening OddWhitening(int m, int segments, double scale) {
  std::vector<detect::ResidualWhitening::Segment> s(static_cast<std::size_t>(segments));
  for (auto& segment : s) {
    segment.mean = Odd(m, 1, scale);
    segment.static_whitener = Odd(m, m, 2 * scale);
    segment.intercept = Odd(m, 1, 3 * scale);
    segment.transition = Odd(m, m, 4 * scale);
    segment.innovation_whitener = Odd(m, m, 5 * scale);
    scale *= 1.5;
  }
  return detect::ResidualWhitening(8, std::move(s));
}

TEST(CalibrationCodec, FitsComeBackBitForBit) {
  experiment::Calibration c;
  c.settings.methods.resize(2);
  c.methods = {{{}, {1.5, std::nan("")}, {0.25, 1.0 / 3.0}, 7.125}, {{}, {}, {}, -0.0}};
  c.whitening = {OddWhitening(3, 4, 1.0), OddWhitening(3, 4, 7.0)};
  detect::RunEffectModel effects;
  effects.segment_samples = 8;
  effects.channels = 3;
  effects.mean = Odd(4, 3, 1.0);
  effects.scale = Odd(4, 3, 2.0);
  effects.directions = Odd(12, 2, 3.0);
  effects.variances = Odd(2, 1, 4.0);
  effects.leftover = Odd(12, 1, 5.0);
  c.run_effects[1] = effects;  // Source 0 has none, and no corrected whitening.
  c.corrected_whitening[1] = OddWhitening(3, 4, 11.0);
  c.noise_equivalent_angle_rad = {1e-3, 0.1 + 0.2, 0.0};

  experiment::Calibration back;
  back.methods.resize(2);
  back.run_effects[0] = effects;  // Replaced by "none".
  const std::string bytes = EncodeCalibrationFits(c);
  DecodeCalibrationFits(bytes, back);
  for (int r = 0; r < experiment::kResidualSourceCount; ++r) {
    ASSERT_EQ(back.whitening[r].segments().size(), 4u);
    EXPECT_EQ(back.whitening[r].segment_samples(), 8);
    for (std::size_t j = 0; j < 4; ++j) {
      const auto& a = c.whitening[r].segments()[j];
      const auto& b = back.whitening[r].segments()[j];
      EXPECT_EQ(Bits(a.mean), Bits(b.mean));
      EXPECT_EQ(Bits(a.static_whitener), Bits(b.static_whitener));
      EXPECT_EQ(Bits(a.intercept), Bits(b.intercept));
      EXPECT_EQ(Bits(a.transition), Bits(b.transition));
      EXPECT_EQ(Bits(a.innovation_whitener), Bits(b.innovation_whitener));
    }
  }
  EXPECT_FALSE(back.run_effects[0].has_value());
  EXPECT_TRUE(back.corrected_whitening[0].segments().empty());
  ASSERT_TRUE(back.run_effects[1].has_value());
  EXPECT_EQ(back.run_effects[1]->segment_samples, 8);
  EXPECT_EQ(back.run_effects[1]->channels, 3);
  EXPECT_EQ(Bits(back.run_effects[1]->directions), Bits(effects.directions));
  EXPECT_EQ(Bits(back.run_effects[1]->leftover), Bits(effects.leftover));
  EXPECT_EQ(Bits(back.corrected_whitening[1].segments()[3].transition),
            Bits(c.corrected_whitening[1].segments()[3].transition));
  EXPECT_EQ(back.noise_equivalent_angle_rad, c.noise_equivalent_angle_rad);
  EXPECT_EQ(Bits(back.methods[0].maxima), Bits(c.methods[0].maxima));
  EXPECT_EQ(back.methods[0].fit.scale, 1.0 / 3.0);
  EXPECT_EQ(back.methods[0].threshold, 7.125);
  EXPECT_TRUE(std::signbit(back.methods[1].threshold));

  experiment::Calibration three;
  three.methods.resize(3);
  EXPECT_THROW(DecodeCalibrationFits(bytes, three), std::invalid_argument);
  EXPECT_THROW(DecodeCalibrationFits(bytes.substr(0, bytes.size() - 1), back),
               std::invalid_argument);
  EXPECT_THROW(DecodeCalibrationFits(bytes + "x", back), std::invalid_argument);
}

TEST(CalibrationCodec, EvaluationSharesComeBackBitForBit) {
  experiment::Evaluation share;
  experiment::EvaluationRun none;
  none.seed = 1000001;
  none.verdicts.resize(2);
  none.verdicts[0].record = detect::MakeRunRecord(std::nullopt, "", 12.5, "rudder_jam", 200.0);
  none.verdicts[0].alarm_time_s = 12.0;
  none.curve_alarm_s.resize(2);
  none.curve_alarm_s[1][3] = 0.1 + 0.2;
  experiment::EvaluationRun jam;
  jam.seed = std::numeric_limits<std::uint64_t>::max();
  jam.kind = sim::FaultKind::kBowPlaneJam;
  jam.fault_time_s = 100.0 / 3.0;
  jam.undetectable = true;
  jam.jam_angle_rad = -0.0;
  jam.healthy_departure_rad = 1e-300;
  jam.signature_snr = {std::nan(""), 4.5};
  share.runs = {none, jam};
  share.paper_blocks.blocks = 12345;
  share.paper_blocks.exceeded = {3, 0, 7};

  const std::string bytes = EncodeEvaluationShare(share);
  const experiment::Evaluation back = DecodeEvaluationShare(bytes);
  ASSERT_EQ(back.runs.size(), 2u);
  EXPECT_EQ(back.runs[0].seed, 1000001u);
  EXPECT_FALSE(back.runs[0].kind.has_value());
  ASSERT_EQ(back.runs[0].verdicts.size(), 2u);
  EXPECT_EQ(back.runs[0].verdicts[0].record.detection_time_s, 12.5);
  EXPECT_EQ(back.runs[0].verdicts[0].record.detected_class, "rudder_jam");
  EXPECT_EQ(back.runs[0].verdicts[0].record.outcome, none.verdicts[0].record.outcome);
  EXPECT_EQ(back.runs[0].verdicts[0].alarm_time_s, 12.0);
  EXPECT_EQ(back.runs[0].curve_alarm_s, none.curve_alarm_s);
  const auto& b = back.runs[1];
  EXPECT_EQ(b.seed, jam.seed);
  EXPECT_EQ(b.kind, sim::FaultKind::kBowPlaneJam);
  EXPECT_EQ(b.fault_time_s, jam.fault_time_s);
  EXPECT_TRUE(b.undetectable);
  EXPECT_TRUE(std::signbit(b.jam_angle_rad));
  EXPECT_EQ(b.healthy_departure_rad, 1e-300);
  EXPECT_TRUE(std::isnan(b.signature_snr[0]));
  EXPECT_EQ(b.signature_snr[1], 4.5);
  EXPECT_TRUE(b.verdicts.empty());
  EXPECT_EQ(back.paper_blocks.blocks, 12345);
  EXPECT_EQ(back.paper_blocks.exceeded, share.paper_blocks.exceeded);

  EXPECT_THROW(DecodeEvaluationShare(bytes.substr(0, bytes.size() - 1)), std::invalid_argument);
  EXPECT_THROW(DecodeEvaluationShare(bytes + "x"), std::invalid_argument);
  std::string bad_kind = bytes;
  bad_kind[16] = 2;  // The first run's kind flag (after the count and the seed): not 0 or 1.
  EXPECT_THROW(DecodeEvaluationShare(bad_kind), std::invalid_argument);
}

}  // namespace calibration_codec_test
}  // namespace subfdc::cluster
