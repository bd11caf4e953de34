// Calibration and evaluation of the residual detectors on a short noisy scenario.

#include <gtest/gtest.h>

#include <boost/math/distributions/binomial.hpp>

#include "../detect/robust_reference.h"
#include "experiment/campaign.h"
#include "experiment/real_vehicle.h"
#include "experiment/robust_evaluation.h"
#include "short_noisy_scenario.h"

namespace subfdc::experiment {
namespace {

using testing_scenarios::ShortNoisyScenario;  // 200 s.

CalibrationSettings SmallCalibration() {
  CalibrationSettings c;
  c.model_runs = 40;
  c.threshold_runs = 30;
  c.false_alarm_per_run = 0.05;
  return c;
}

TEST(RobustEvaluation, CalibrationIsReproducibleFromItsSeedsOnAnyThreadCount) {
  CalibrationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Calibration a = Calibrate(ShortNoisyScenario(), SmallCalibration(), one);
  const Calibration b = Calibrate(ShortNoisyScenario(), SmallCalibration(), two);
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (std::size_t j = 0; j < a.methods.size(); ++j) {
    EXPECT_EQ(a.methods[j].maxima, b.methods[j].maxima);
    EXPECT_EQ(a.methods[j].threshold, b.methods[j].threshold);
  }
  EXPECT_EQ(a.noise_equivalent_angle_rad, b.noise_equivalent_angle_rad);
  // Another first seed gives other thresholds.
  CalibrationSettings other = SmallCalibration();
  other.first_seed = 501;
  const Calibration c = Calibrate(ShortNoisyScenario(), other, two);
  EXPECT_NE(a.methods[0].maxima, c.methods[0].maxima);
}

TEST(RobustEvaluation, EvaluationSeedsMustBeFresh) {
  const Calibration cal = Calibrate(ShortNoisyScenario(), SmallCalibration());
  EvaluationSettings e;
  e.first_seed = 60;  // Inside 1 .. 70.
  e.seeds = 2;
  EXPECT_THROW(Evaluate(cal, e), std::invalid_argument);
}

// With a target of 5 % per run, the false alarms on 120 fresh no-fault seeds stay inside the
// central 99.9 % of Binomial(120, 0.05)... if the fitted tail is right; the fit is tested here,
// on seeds it never saw.
TEST(RobustEvaluation, NoFaultFalseAlarmsMatchTheCalibratedTarget) {
  const Calibration cal = Calibrate(ShortNoisyScenario(), SmallCalibration());
  EvaluationSettings e;
  e.first_seed = 10001;
  e.seeds = 120;
  e.kinds = {};
  const Evaluation ev = Evaluate(cal, e);
  const boost::math::binomial_distribution<double> expected(120, 0.05);
  const double lo = boost::math::quantile(expected, 0.0005);
  const double hi = boost::math::quantile(boost::math::complement(expected, 0.0005));
  for (std::size_t j = 0; j + 1 < ev.summaries.size(); ++j) {
    const auto& m = ev.summaries[j];
    EXPECT_EQ(m.no_fault_runs, 120);
    EXPECT_GE(m.false_alarms, lo) << m.name;
    EXPECT_LE(m.false_alarms, hi) << m.name;
  }
}

// Each jam class at a fixed time on a few fixed seeds is detected and named, with its time and
// angle estimated.
TEST(RobustEvaluation, ClassifiesEachJamOnFixedSeeds) {
  CalibrationSettings c = SmallCalibration();
  c.false_alarm_per_run = 1e-3;
  const Calibration cal = Calibrate(ShortNoisyScenario(), c);
  EvaluationSettings e;
  e.first_seed = 20001;
  e.seeds = 3;
  e.first_fault_s = 80.0;
  e.last_fault_s = 120.0;
  e.undetectable_window_s = 60.0;
  const Evaluation ev = Evaluate(cal, e);
  for (const auto& run : ev.runs) {
    if (!run.kind || run.undetectable) continue;
    const MethodVerdict& v = run.verdicts[0];  // innovation_mewma
    EXPECT_EQ(v.record.outcome, detect::RunOutcome::kCorrect)
        << sim::FaultKindName(*run.kind) << " seed " << run.seed << " detected "
        << v.record.detected_class;
    ASSERT_TRUE(v.diagnosis.has_value());
    EXPECT_NEAR(v.diagnosis->jam_time_s, *run.fault_time_s, 5.0);
    EXPECT_LE(v.diagnosis->jam_time_s, *v.record.detection_time_s);
  }
}

EvaluationSettings OneSeedWithJamsAt80To120s() {
  EvaluationSettings e;
  e.first_seed = 30001;
  e.seeds = 1;
  e.first_fault_s = 80.0;
  e.last_fault_s = 120.0;
  return e;
}

// A faulted evaluation run branches from its no-fault run at the fault; judging the same seed and
// fault from t = 0 gives the same verdict, bit for bit.
TEST(RobustEvaluation, BranchedRunsEqualRunsFromTheStart) {
  const Calibration cal = Calibrate(ShortNoisyScenario(), SmallCalibration());
  const EvaluationSettings e = OneSeedWithJamsAt80To120s();
  const Evaluation ev = Evaluate(cal, e);
  for (const auto& run : ev.runs) {
    std::vector<sim::Fault> faults;
    if (run.kind) faults.push_back({*run.kind, *run.fault_time_s, std::nullopt});
    const std::vector<MethodVerdict> direct =
        CalibrationJudge(cal, e.paper).JudgeRun(run.seed, faults);
    ASSERT_EQ(direct.size(), run.verdicts.size());
    for (std::size_t j = 0; j < direct.size(); ++j) {
      EXPECT_EQ(direct[j].record.detection_time_s, run.verdicts[j].record.detection_time_s)
          << ev.method_names[j];
      EXPECT_EQ(direct[j].record.detected_class, run.verdicts[j].record.detected_class)
          << ev.method_names[j];
    }
  }
}

// The signature-to-noise ratio of a jam, as Evaluate finds it on its branched run, equals the one
// computed from the whole faulted and no-fault runs simulated apart.
TEST(RobustEvaluation, SignatureToNoiseRatioIsTheWhitenedDifferenceOfTheTwoRuns) {
  const Calibration cal = Calibrate(ShortNoisyScenario(), SmallCalibration());
  const EvaluationSettings e = OneSeedWithJamsAt80To120s();
  const Evaluation ev = Evaluate(cal, e);
  const sim::TwinSimulation twin(cal.scenario);
  const BasisTrajectory basis = SimulateBasis(twin);
  const std::size_t n = basis.t_s.size();
  const RealTrajectory healthy =
      SimulateReal(twin, cal.scenario, e.first_seed, basis, 0, nullptr, {}, false, n);
  const RunResiduals h =
      ComputeResiduals(twin.vehicle(), cal.scenario, basis, healthy, cal.settings.channels);
  const auto window =
      static_cast<std::size_t>(e.undetectable_window_s / cal.scenario.sample_time_s);
  int faulted = 0;
  for (const auto& run : ev.runs) {
    if (!run.kind) {
      EXPECT_EQ(run.signature_snr[0], 0.0);
      continue;
    }
    ++faulted;
    const std::vector<sim::Fault> faults = {{*run.kind, *run.fault_time_s, std::nullopt}};
    const RealTrajectory real =
        SimulateReal(twin, cal.scenario, run.seed, basis, 0, nullptr, faults, false, n);
    const RunResiduals f =
        ComputeResiduals(twin.vehicle(), cal.scenario, basis, real, cal.settings.channels);
    // The sample whose interval the fault falls in: the branch starts there.
    std::size_t k_fault = 0;
    while (k_fault + 1 < n && basis.t_s[k_fault + 1] <= *run.fault_time_s) ++k_fault;
    for (int r = 0; r < kResidualSourceCount; ++r) {
      double energy = 0.0;
      Eigen::VectorXd zf, zh;
      for (std::size_t k = k_fault; k <= std::min(n - 1, k_fault + window); ++k) {
        const auto i = static_cast<Eigen::Index>(k);
        const Eigen::VectorXd ef = f.rows[r].row(i).transpose(), eh = h.rows[r].row(i).transpose();
        const Eigen::VectorXd pf = f.rows[r].row(i - 1).transpose(),
                              ph = h.rows[r].row(i - 1).transpose();
        cal.whitening[r].Whiten(detect::WhiteningForm::kInnovation, static_cast<long>(k), ef, &pf,
                                zf);
        cal.whitening[r].Whiten(detect::WhiteningForm::kInnovation, static_cast<long>(k), eh, &ph,
                                zh);
        energy += (zf - zh).squaredNorm();
      }
      EXPECT_GT(energy, 0.0);
      EXPECT_NEAR(run.signature_snr[r], std::sqrt(energy), 1e-9 * std::sqrt(energy))
          << sim::FaultKindName(*run.kind) << " residual " << r;
    }
  }
  EXPECT_EQ(faulted, 3);
}

// A noise study judged by a calibration: every run carries the verdicts CalibrationJudge::JudgeRun
// gives its seed and jam, the summary counts them, and the progress counts each run once, judged.
TEST(RobustEvaluation, CampaignRunsAreJudgedByTheCalibration) {
  const Calibration cal = Calibrate(ShortNoisyScenario(), SmallCalibration());
  RunRequest base = PaperRunRequest();
  base.scenario = ShortNoisyScenario();
  NoiseStudy study;
  study.seeds = 3;
  study.first_seed = 40001;
  study.fault_time_s = 100.0;
  study.cases = {sim::FaultKind::kSternPlaneJam, sim::FaultKind::kBowPlaneJam, std::nullopt};
  CampaignOptions options;
  options.calibration = &cal;
  std::vector<std::size_t> progress;  // Serialized by the campaign.
  options.on_progress = [&progress](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 9u);
    progress.push_back(done);
  };
  const CampaignResult result = RunCampaign(PlanNoiseStudy(base, study), options);
  ASSERT_EQ(result.runs.size(), 9u);
  EXPECT_EQ(progress, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  ASSERT_EQ(result.residual_methods.size(), cal.methods.size());
  ASSERT_EQ(result.residual_summaries.size(), cal.methods.size());
  std::vector<int> false_alarms(cal.methods.size(), 0), correct(cal.methods.size(), 0);
  for (const auto& run : result.runs) {
    std::vector<sim::Fault> faults;
    if (run.fault_kind) faults.push_back({*run.fault_kind, *run.fault_time_s, std::nullopt});
    const std::vector<MethodVerdict> direct =
        CalibrationJudge(cal, base.detector).JudgeRun(*run.noise_seed, faults);
    ASSERT_EQ(run.residual_verdicts.size() + 1, direct.size());  // without the paper's verdict
    for (std::size_t j = 0; j < run.residual_verdicts.size(); ++j) {
      const auto& rec = run.residual_verdicts[j].record;
      EXPECT_EQ(rec.detection_time_s, direct[j].record.detection_time_s);
      EXPECT_EQ(rec.detected_class, direct[j].record.detected_class);
      if (!run.fault_kind && rec.detection_time_s) ++false_alarms[j];
      if (rec.outcome == detect::RunOutcome::kCorrect) ++correct[j];
    }
  }
  for (std::size_t j = 0; j < cal.methods.size(); ++j) {
    const MethodSummary& m = result.residual_summaries[j];
    EXPECT_EQ(m.name, cal.methods[j].method.name);
    EXPECT_EQ(m.no_fault_runs, 3);
    EXPECT_EQ(m.false_alarms, false_alarms[j]);
    EXPECT_EQ(m.correct, correct[j]);
    ASSERT_EQ(m.kinds.size(), 2u);
    EXPECT_EQ(m.kinds[0].kind, sim::FaultKind::kSternPlaneJam);
    EXPECT_EQ(m.kinds[1].kind, sim::FaultKind::kBowPlaneJam);
    EXPECT_EQ(m.kinds[0].runs, 3);
  }
  // Without a calibration nothing is judged.
  const CampaignResult plain = RunCampaign(PlanNoiseStudy(base, study));
  EXPECT_TRUE(plain.residual_methods.empty());
  for (const auto& run : plain.runs) EXPECT_TRUE(run.residual_verdicts.empty());
}

// Measurements brought from outside (here: the real vehicle's, recorded) are judged as the run
// that made them, and a record cut short is judged on what it has.
TEST(RobustEvaluation, MeasurementsAreJudgedAsTheRunThatMadeThem) {
  const Calibration cal = Calibrate(ShortNoisyScenario(), SmallCalibration());
  const sim::TwinSimulation twin(cal.scenario);
  const BasisTrajectory basis = SimulateBasis(twin);
  const std::vector<sim::Fault> faults = {{sim::FaultKind::kRudderJam, 100.0, std::nullopt}};
  const std::uint64_t seed = 50001;
  const RealTrajectory real =
      SimulateReal(twin, cal.scenario, seed, basis, 0, nullptr, faults, false, basis.t_s.size());
  // One judge serves every call: a call leaves nothing behind for the next.
  const CalibrationJudge judge(cal, PaperDetectorSettings());
  const auto brought = judge.JudgeMeasurements(real.measured, real.commanded_rad);
  const auto direct = judge.JudgeRun(seed, faults);
  ASSERT_EQ(brought.size(), direct.size());
  for (std::size_t j = 0; j < direct.size(); ++j) {
    EXPECT_EQ(brought[j].record.detection_time_s, direct[j].record.detection_time_s);
    EXPECT_EQ(brought[j].record.detected_class, direct[j].record.detected_class);
  }
  ASSERT_TRUE(brought[0].record.detection_time_s.has_value());
  EXPECT_EQ(brought[0].record.detected_class, "rudder_jam");
  // The first 101.5 s only: the charts are causal, so each alarm is the whole record's when that
  // came by then, and none otherwise.
  const std::size_t cut = 813;
  const std::vector<sim::Measurement> early(real.measured.begin(), real.measured.begin() + cut);
  const std::vector<sim::SurfaceAngles> early_cmd(real.commanded_rad.begin(),
                                                  real.commanded_rad.begin() + cut);
  const auto cut_short = judge.JudgeMeasurements(early, early_cmd);
  int alarms_by_then = 0;
  for (std::size_t j = 0; j + 1 < direct.size(); ++j) {
    const auto& whole = brought[j].alarm_time_s;
    if (whole && *whole <= basis.t_s[cut - 1]) {
      ++alarms_by_then;
      EXPECT_EQ(cut_short[j].alarm_time_s, whole);
    } else {
      EXPECT_FALSE(cut_short[j].alarm_time_s.has_value());
    }
  }
  EXPECT_GT(alarms_by_then, 0);
  EXPECT_THROW(judge.JudgeMeasurements(early, real.commanded_rad), std::invalid_argument);
}

// The real vehicle of one seed, simulated alone, is the one TwinSimulation flies for that seed:
// same sensor model, same mismatched model, bit for bit.
TEST(RobustEvaluation, RealVehicleOfASeedIsTheTwinSimulations) {
  sim::Scenario s = sim::RealisticScenario();
  s.maneuver.duration_s = 30.0;
  const sim::TwinSimulation nominal(s);
  const BasisTrajectory basis = SimulateBasis(nominal);
  for (std::uint64_t seed : {3u, 4u}) {
    sim::Scenario seeded = s;
    seeded.noise_seed = seed;
    const std::vector<sim::Sample> twin = sim::SimulateScenario(seeded);
    const RealTrajectory real = SimulateReal(nominal, s, seed, basis, 0, nullptr, {});
    ASSERT_EQ(real.measured.size(), twin.size());
    for (std::size_t k = 0; k < twin.size(); ++k) {
      ASSERT_EQ(real.measured[k], twin[k].real.measured) << "seed " << seed << " sample " << k;
      ASSERT_EQ(basis.measured[k], twin[k].basis.measured) << "sample " << k;
    }
  }
}

TEST(RobustEvaluation, DelaySummaryMatchesNumpy) {
  const auto& ref = testing::LoadRobustReference(std::string(SUBFDC_TESTS_DIR) +
                                                 "/../detect/robust_reference.py");
  const Eigen::MatrixXd& d = ref.matrix("delays");
  const DelaySummary s = SummarizeDelays(std::vector<double>(d.data(), d.data() + d.size()));
  EXPECT_EQ(s.count, d.size());
  EXPECT_NEAR(s.median_s, ref.scalar("delays_median"), 1e-12);
  EXPECT_NEAR(s.p95_s, ref.scalar("delays_p95"), 1e-12);
  EXPECT_EQ(s.max_s, d.maxCoeff());
}

}  // namespace
}  // namespace subfdc::experiment
