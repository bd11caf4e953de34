// Calibration and evaluation run in shares of their seeds (as subfdc-mpi runs them over
// processes) equal the same run whole, bit for bit.

#include <gtest/gtest.h>

#include <numeric>

#include "experiment/residual_detection.h"
#include "experiment/robust_evaluation.h"
#include "short_noisy_scenario.h"

namespace subfdc::experiment {
namespace shares_test {

sim::Scenario ShortScenario() {
  return testing_scenarios::ShortNoisyScenario(120.0);
}

/// Every default method, so that the run effects (and their second pass) are calibrated too.
CalibrationSettings SmallSettings() {
  CalibrationSettings c;
  c.model_runs = 20;
  c.threshold_runs = 12;
  c.run_effect_modes = 4;
  c.false_alarm_per_run = 0.05;
  return c;
}

/// [p * n / parts, (p + 1) * n / parts): the contiguous blocks subfdc-mpi gives its processes.
std::vector<std::size_t> Block(std::size_t n, std::size_t parts, std::size_t p) {
  std::vector<std::size_t> out((p + 1) * n / parts - p * n / parts);
  std::iota(out.begin(), out.end(), p * n / parts);
  return out;
}

bool Same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

void ExpectSameWhitening(const detect::ResidualWhitening& a, const detect::ResidualWhitening& b) {
  ASSERT_EQ(a.segments().size(), b.segments().size());
  EXPECT_EQ(a.segment_samples(), b.segment_samples());
  for (std::size_t j = 0; j < a.segments().size(); ++j) {
    const auto& x = a.segments()[j];
    const auto& y = b.segments()[j];
    EXPECT_TRUE(Same(x.mean, y.mean)) << "segment " << j;
    EXPECT_TRUE(Same(x.static_whitener, y.static_whitener)) << "segment " << j;
    EXPECT_TRUE(Same(x.intercept, y.intercept)) << "segment " << j;
    EXPECT_TRUE(Same(x.transition, y.transition)) << "segment " << j;
    EXPECT_TRUE(Same(x.innovation_whitener, y.innovation_whitener)) << "segment " << j;
  }
}

TEST(CalibrationShares, SharesAddedInOrderGiveTheWholeCalibrationBitForBit) {
  const CalibrationSettings settings = SmallSettings();
  CalibrationOptions two;
  two.threads = 2;
  const Calibration whole = Calibrate(ShortScenario(), settings, two);

  // One fit adds every run; two other processes' worth of passes only run their blocks, having
  // adopted what the fit had fitted before each pass. Blocks of 3 parts, run in reverse order.
  CalibrationPasses fit(ShortScenario(), settings);
  std::vector<CalibrationPasses> others;
  others.emplace_back(ShortScenario(), settings);
  others.emplace_back(ShortScenario(), settings);
  ASSERT_EQ(fit.Passes().size(), 3u);  // A method removes run effects: three passes.
  CalibrationOptions one;
  one.threads = 1;
  for (CalibrationPass pass : fit.Passes()) {
    std::vector<std::vector<std::pair<std::size_t, CalibrationRunData>>> parts(3);
    for (std::size_t p = 3; p-- > 0;) {
      CalibrationPasses& runner = p == 0 ? fit : others[p - 1];
      if (p > 0) runner.Adopt(fit.calibration());
      runner.RunShare(
          pass, Block(fit.Runs(pass), 3, p), p == 1 ? two : one,
          [&](std::size_t i, const CalibrationRunData& d) { parts[p].emplace_back(i, d); });
    }
    for (auto& part : parts) {
      for (auto& [i, d] : part) fit.Add(pass, i, std::move(d));
    }
    fit.Finish(pass);
  }
  const Calibration& shared = fit.calibration();
  for (int r = 0; r < kResidualSourceCount; ++r) {
    ExpectSameWhitening(whole.whitening[r], shared.whitening[r]);
    ExpectSameWhitening(whole.corrected_whitening[r], shared.corrected_whitening[r]);
    ASSERT_EQ(whole.run_effects[r].has_value(), shared.run_effects[r].has_value());
    if (whole.run_effects[r]) {
      const auto& a = *whole.run_effects[r];
      const auto& b = *shared.run_effects[r];
      EXPECT_TRUE(Same(a.mean, b.mean));
      EXPECT_TRUE(Same(a.scale, b.scale));
      EXPECT_TRUE(Same(a.directions, b.directions));
      EXPECT_TRUE(Same(a.variances, b.variances));
      EXPECT_TRUE(Same(a.leftover, b.leftover));
    }
  }
  EXPECT_EQ(whole.noise_equivalent_angle_rad, shared.noise_equivalent_angle_rad);
  ASSERT_EQ(whole.methods.size(), shared.methods.size());
  for (std::size_t j = 0; j < whole.methods.size(); ++j) {
    EXPECT_EQ(whole.methods[j].maxima, shared.methods[j].maxima) << whole.methods[j].method.name;
    EXPECT_EQ(whole.methods[j].threshold, shared.methods[j].threshold);
    EXPECT_GT(shared.methods[j].threshold, 0.0);
  }
}

/// Every fitted quantity of two calibrations equal, bit for bit.
void ExpectSameCalibration(const Calibration& a, const Calibration& b) {
  for (int r = 0; r < kResidualSourceCount; ++r) {
    ExpectSameWhitening(a.whitening[r], b.whitening[r]);
    ExpectSameWhitening(a.corrected_whitening[r], b.corrected_whitening[r]);
    ASSERT_EQ(a.run_effects[r].has_value(), b.run_effects[r].has_value());
    if (a.run_effects[r]) {
      EXPECT_TRUE(Same(a.run_effects[r]->mean, b.run_effects[r]->mean));
      EXPECT_TRUE(Same(a.run_effects[r]->scale, b.run_effects[r]->scale));
      EXPECT_TRUE(Same(a.run_effects[r]->directions, b.run_effects[r]->directions));
      EXPECT_TRUE(Same(a.run_effects[r]->variances, b.run_effects[r]->variances));
      EXPECT_TRUE(Same(a.run_effects[r]->leftover, b.run_effects[r]->leftover));
    }
  }
  EXPECT_EQ(a.noise_equivalent_angle_rad, b.noise_equivalent_angle_rad);
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (std::size_t j = 0; j < a.methods.size(); ++j) {
    EXPECT_EQ(a.methods[j].maxima, b.methods[j].maxima) << a.methods[j].method.name;
    EXPECT_EQ(a.methods[j].fit.location, b.methods[j].fit.location);
    EXPECT_EQ(a.methods[j].fit.scale, b.methods[j].fit.scale);
    EXPECT_EQ(a.methods[j].threshold, b.methods[j].threshold);
  }
}

TEST(CalibrationShares, ResidualsKeptForTheCorrectedPassGiveTheCalibrationOfRunsSimulatedTwice) {
  const CalibrationSettings settings = SmallSettings();
  // Both sources' residuals of one run: samples x channels x 8 bytes each.
  const std::size_t run_bytes = ShortScenario().SampleCount() * settings.channels.size() * 8 * 2;
  CalibrationOptions none;
  none.max_kept_residual_bytes = 0;
  CalibrationOptions seven;  // Seven runs' worth and a little: the first seven runs kept.
  seven.max_kept_residual_bytes = 7 * run_bytes + run_bytes / 2;
  CalibrationOptions all;
  all.max_kept_residual_bytes = 100 * run_bytes;

  // What is kept, run through the passes by hand in three shares: 5 runs kept of the second
  // (runs 6 to 10 of 6 to 12), after which the third (runs 13 to 19) finds room for 2 more.
  CalibrationPasses fit(ShortScenario(), settings);
  const std::vector<std::size_t> first = Block(fit.Runs(CalibrationPass::kModel), 3, 0);
  const std::vector<std::size_t> second = Block(fit.Runs(CalibrationPass::kModel), 3, 1);
  const std::vector<std::size_t> third = Block(fit.Runs(CalibrationPass::kModel), 3, 2);
  CalibrationOptions five;
  five.max_kept_residual_bytes = 5 * run_bytes;
  auto add = [&](CalibrationPass pass) {
    return [&fit, pass](std::size_t i, const CalibrationRunData& d) { fit.Add(pass, i, d); };
  };
  fit.RunShare(CalibrationPass::kModel, first, none, add(CalibrationPass::kModel));
  EXPECT_EQ(fit.KeptRuns(), 0u);
  fit.RunShare(CalibrationPass::kModel, second, five, add(CalibrationPass::kModel));
  EXPECT_EQ(fit.KeptRuns(), 5u);
  fit.RunShare(CalibrationPass::kModel, third, seven, add(CalibrationPass::kModel));
  EXPECT_EQ(fit.KeptRuns(), 7u);
  fit.Finish(CalibrationPass::kModel);
  for (const auto* share : {&first, &second, &third}) {
    fit.RunShare(CalibrationPass::kCorrectedModel, *share, none,
                 add(CalibrationPass::kCorrectedModel));
  }
  EXPECT_EQ(fit.KeptRuns(), 0u);  // Read and released.
  fit.Finish(CalibrationPass::kCorrectedModel);
  fit.RunShare(CalibrationPass::kThreshold, Block(fit.Runs(CalibrationPass::kThreshold), 1, 0),
               none, add(CalibrationPass::kThreshold));
  fit.Finish(CalibrationPass::kThreshold);

  const Calibration twice = Calibrate(ShortScenario(), settings, none);
  ExpectSameCalibration(twice, fit.calibration());
  ExpectSameCalibration(twice, Calibrate(ShortScenario(), settings, seven));
  ExpectSameCalibration(twice, Calibrate(ShortScenario(), settings, all));
}

TEST(CalibrationShares, RunsMustBeAddedInOrderAndEveryRunBeforeTheFit) {
  CalibrationPasses fit(ShortScenario(), SmallSettings());
  std::vector<std::pair<std::size_t, CalibrationRunData>> runs;
  fit.RunShare(CalibrationPass::kModel, {0, 1}, {},
               [&](std::size_t i, const CalibrationRunData& d) { runs.emplace_back(i, d); });
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].first, 1u);
  EXPECT_THROW(fit.Add(CalibrationPass::kModel, 1, runs[1].second), std::invalid_argument);
  fit.Add(CalibrationPass::kModel, 0, runs[0].second);
  EXPECT_THROW(fit.Add(CalibrationPass::kModel, 0, runs[0].second), std::invalid_argument);
  EXPECT_THROW(fit.Finish(CalibrationPass::kModel), std::invalid_argument);
  EXPECT_THROW(fit.RunShare(CalibrationPass::kModel, {3, 2}, {}, {}), std::invalid_argument);
  EXPECT_THROW(fit.RunShare(CalibrationPass::kThreshold, {12}, {}, {}), std::invalid_argument);
}

// The thread that finishes a run hands on the runs before it that wait, so on_run's exception
// can escape another run's thread. It is the failure of the run on_run was handed, whichever
// thread, and no run is handed on after it, that one again included.
TEST(CalibrationShares, AFailingOnRunIsTheFailureOfTheRunItWasHandedAndEndsTheHandingOn) {
  CalibrationPasses fit(ShortScenario(), SmallSettings());
  std::vector<std::size_t> runs(fit.Runs(CalibrationPass::kModel));
  std::iota(runs.begin(), runs.end(), std::size_t{0});
  CalibrationOptions two;
  two.threads = 2;
  std::vector<std::size_t> handed;
  try {
    fit.RunShare(CalibrationPass::kModel, runs, two, [&](std::size_t i, const CalibrationRunData&) {
      handed.push_back(i);
      if (i == 5) throw std::runtime_error("refused");
    });
    ADD_FAILURE() << "RunShare did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 5: refused");
  }
  EXPECT_EQ(handed, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
}

TEST(EvaluationShares, MergedSharesEqualTheWholeEvaluation) {
  const Calibration cal = Calibrate(ShortScenario(), SmallSettings());
  EvaluationSettings e;
  e.first_seed = 40001;
  e.seeds = 5;
  e.fault_seeds = 3;  // Seeds 3 and 4 have no faulted runs: shares of both kinds.
  e.first_fault_s = 40.0;
  e.last_fault_s = 80.0;
  const Evaluation whole = Evaluate(cal, e);
  std::vector<Evaluation> shares;
  for (std::size_t p = 0; p < 3; ++p) {
    EvaluationOptions o;
    o.threads = 1;
    o.only_seeds = Block(5, 3, p);
    shares.push_back(Evaluate(cal, e, o));
  }
  EXPECT_THROW(MergeEvaluationShares({shares[1], shares[0]}), std::invalid_argument);
  const Evaluation merged = MergeEvaluationShares(shares);
  ASSERT_EQ(whole.runs.size(), 5u + 3u * e.kinds.size());
  ASSERT_EQ(merged.runs.size(), whole.runs.size());
  for (std::size_t r = 0; r < whole.runs.size(); ++r) {
    const EvaluationRun& a = whole.runs[r];
    const EvaluationRun& b = merged.runs[r];
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.fault_time_s, b.fault_time_s);
    EXPECT_EQ(a.undetectable, b.undetectable);
    EXPECT_EQ(a.jam_angle_rad, b.jam_angle_rad);
    EXPECT_EQ(a.signature_snr, b.signature_snr);
    EXPECT_EQ(a.curve_alarm_s, b.curve_alarm_s);
    ASSERT_EQ(a.verdicts.size(), b.verdicts.size());
    for (std::size_t j = 0; j < a.verdicts.size(); ++j) {
      EXPECT_EQ(a.verdicts[j].record.detection_time_s, b.verdicts[j].record.detection_time_s);
      EXPECT_EQ(a.verdicts[j].record.detected_class, b.verdicts[j].record.detected_class);
      EXPECT_EQ(a.verdicts[j].alarm_time_s, b.verdicts[j].alarm_time_s);
    }
  }
  EXPECT_EQ(whole.paper_blocks.blocks, merged.paper_blocks.blocks);
  EXPECT_GT(merged.paper_blocks.blocks, 0);
  EXPECT_EQ(whole.paper_blocks.exceeded, merged.paper_blocks.exceeded);
  ASSERT_EQ(whole.summaries.size(), merged.summaries.size());
  for (std::size_t j = 0; j < whole.summaries.size(); ++j) {
    const MethodSummary& a = whole.summaries[j];
    const MethodSummary& b = merged.summaries[j];
    EXPECT_EQ(a.no_fault_runs, b.no_fault_runs);
    EXPECT_EQ(a.false_alarms, b.false_alarms);
    EXPECT_EQ(a.detectable, b.detectable);
    EXPECT_EQ(a.correct, b.correct);
    EXPECT_EQ(a.correct_delay.median_s, b.correct_delay.median_s);
    EXPECT_EQ(a.correct_delay.max_s, b.correct_delay.max_s);
  }
}

}  // namespace shares_test
}  // namespace subfdc::experiment
