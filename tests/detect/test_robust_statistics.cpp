// The residual detectors' statistics against tests/detect/robust_reference.py (numpy/scipy).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

#include "detect/residual_whitening.h"
#include "detect/run_effects.h"
#include "detect/sequential_statistics.h"
#include "detect/tail_threshold.h"
#include "robust_reference.h"

namespace subfdc::detect {
namespace {

const testing::RobustReference& Reference() {
  return testing::LoadRobustReference(std::string(SUBFDC_TESTS_DIR) + "/robust_reference.py");
}

Eigen::VectorXd ChartOver(const ChartSettings& settings, const Eigen::MatrixXd& z) {
  SequentialChart chart(settings, static_cast<int>(z.cols()));
  Eigen::VectorXd out(z.rows());
  for (Eigen::Index k = 0; k < z.rows(); ++k) out(k) = chart.Update(z.row(k).transpose());
  return out;
}

void ExpectClose(const Eigen::VectorXd& actual, const Eigen::MatrixXd& expected, double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index k = 0; k < actual.size(); ++k) {
    EXPECT_NEAR(actual(k), expected(k), tol * (1.0 + std::abs(expected(k)))) << "at " << k;
  }
}

TEST(SequentialChart, MewmaMatchesLowryRecursion) {
  const auto& ref = Reference();
  for (double lambda : {0.1, 0.3}) {
    ChartSettings s;
    s.kind = ChartKind::kMewma;
    s.lambda = lambda;
    std::ostringstream name;
    name << "mewma_" << lambda;
    ExpectClose(ChartOver(s, ref.matrix("z")), ref.matrix(name.str()), 1e-12);
  }
}

TEST(SequentialChart, McusumMatchesCrosierRecursion) {
  const auto& ref = Reference();
  for (double k_ref : {0.0, 0.5}) {
    ChartSettings s;
    s.kind = ChartKind::kMcusum;
    s.reference = k_ref;
    std::ostringstream name;
    name << "mcusum_" << k_ref;
    ExpectClose(ChartOver(s, ref.matrix("z")), ref.matrix(name.str()), 1e-12);
  }
}

TEST(SequentialChart, WindowT2MatchesDirectMean) {
  const auto& ref = Reference();
  for (int n : {1, 7}) {
    ChartSettings s;
    s.kind = ChartKind::kWindowT2;
    s.window = n;
    ExpectClose(ChartOver(s, ref.matrix("z")), ref.matrix("window_t2_" + std::to_string(n)), 1e-12);
  }
}

TEST(SequentialChart, ResetGivesTheSameStatisticsAgain) {
  const auto& z = Reference().matrix("z");
  ChartSettings s;
  s.kind = ChartKind::kWindowT2;
  s.window = 5;
  SequentialChart chart(s, 3);
  const double first = chart.Update(z.row(0).transpose());
  chart.Update(z.row(1).transpose());
  chart.Reset();
  EXPECT_EQ(chart.Update(z.row(0).transpose()), first);
}

TEST(SequentialChart, RejectsBadSettings) {
  ChartSettings s;
  s.lambda = 0.0;
  EXPECT_THROW(SequentialChart(s, 3), std::invalid_argument);
  s = {};
  s.kind = ChartKind::kMcusum;
  s.reference = -1.0;
  EXPECT_THROW(SequentialChart(s, 3), std::invalid_argument);
  s = {};
  s.kind = ChartKind::kWindowT2;
  s.window = 0;
  EXPECT_THROW(SequentialChart(s, 3), std::invalid_argument);
  EXPECT_THROW(SequentialChart(ChartSettings{}, 0), std::invalid_argument);
}

TEST(ResidualWhitening, StaticAndInnovationFormsMatchNumpy) {
  const auto& ref = Reference();
  const Eigen::MatrixXd& stacked = ref.matrix("runs");
  const auto segment = static_cast<int>(ref.scalar("segment"));
  const Eigen::Index n = ref.matrix("z_static").rows();
  const Eigen::Index m = stacked.cols();
  const Eigen::Index runs = stacked.rows() / n;
  ResidualMomentAccumulator moments(static_cast<int>(m), static_cast<int>(n), segment);
  for (Eigen::Index r = 0; r < runs; ++r) moments.AddRun(stacked.middleRows(r * n, n));
  const ResidualWhitening whitening(moments);
  const Eigen::MatrixXd run0 = stacked.topRows(n);
  Eigen::VectorXd z(m);
  for (auto form : {WhiteningForm::kStatic, WhiteningForm::kInnovation}) {
    const Eigen::MatrixXd& expected =
        ref.matrix(form == WhiteningForm::kStatic ? "z_static" : "z_innovation");
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::VectorXd e = run0.row(k).transpose();
      const Eigen::VectorXd prev = k > 0 ? Eigen::VectorXd(run0.row(k - 1).transpose()) : e;
      whitening.Whiten(form, k, e, k > 0 ? &prev : nullptr, z);
      for (Eigen::Index c = 0; c < m; ++c) {
        EXPECT_NEAR(z(c), expected(k, c), 1e-8 * (1.0 + std::abs(expected(k, c))))
            << "form " << static_cast<int>(form) << " sample " << k << " channel " << c;
      }
    }
  }
}

TEST(ResidualWhitening, TooFewRunsForASegmentIsAnError) {
  // One run gives each 4-sample segment 4 samples; 3 channels need 5.
  ResidualMomentAccumulator moments(3, 8, 4);
  moments.AddRun(Eigen::MatrixXd::Random(8, 3));
  EXPECT_THROW(ResidualWhitening{moments}, std::invalid_argument);
  moments.AddRun(Eigen::MatrixXd::Random(8, 3));
  EXPECT_NO_THROW(ResidualWhitening{moments});
  EXPECT_THROW(moments.AddRun(Eigen::MatrixXd::Zero(7, 3)), std::invalid_argument);
}

// The reference's runs with run effects: every run but the last (the model's), its sizes.
struct EffectRuns {
  Eigen::MatrixXd stacked;
  int segment = 1;
  Eigen::Index n = 0, runs = 0;
  std::vector<Eigen::MatrixXd> model_means;
};

EffectRuns LoadEffectRuns() {
  const auto& ref = Reference();
  EffectRuns out;
  out.stacked = ref.matrix("effect_runs");
  out.segment = static_cast<int>(ref.scalar("effect_segment"));
  out.n = ref.matrix("effect_corrected_2").rows();
  out.runs = out.stacked.rows() / out.n;
  for (Eigen::Index r = 0; r + 1 < out.runs; ++r) {
    out.model_means.push_back(SegmentMeans(out.stacked.middleRows(r * out.n, out.n), out.segment));
  }
  return out;
}

TEST(RunEffects, ModelAndCausalCorrectionMatchNumpy) {
  const auto& ref = Reference();
  const EffectRuns data = LoadEffectRuns();
  const std::vector<Eigen::MatrixXd>& means = data.model_means;
  const int segment = data.segment;
  const Eigen::Index n = data.n;
  const Eigen::MatrixXd new_run = data.stacked.bottomRows(n);
  for (int modes : {2, 3, 12}) {
    const std::string tag = "_" + std::to_string(modes);
    const RunEffectModel model = FitRunEffects(means, segment, modes);
    ASSERT_EQ(model.modes(), modes);
    ExpectClose(model.variances, ref.matrix("effect_variances" + tag).transpose(), 1e-10);
    ExpectClose(model.leftover, ref.matrix("effect_leftover" + tag).transpose(), 1e-10);
    // Directions are defined up to sign: compare the projection they span.
    const Eigen::MatrixXd projection = model.directions * model.directions.transpose();
    const Eigen::MatrixXd& expected = ref.matrix("effect_projection" + tag);
    EXPECT_LT((projection - expected).cwiseAbs().maxCoeff(), 1e-10);
    RunEffectCorrection correction(model);
    const Eigen::MatrixXd& corrected = ref.matrix("effect_corrected" + tag);
    Eigen::VectorXd out;
    for (Eigen::Index k = 0; k < n; ++k) {
      correction.Correct(new_run.row(k).transpose(), out);
      for (Eigen::Index c = 0; c < out.size(); ++c) {
        EXPECT_NEAR(out(c), corrected(k, c), 1e-10) << "sample " << k << " channel " << c;
      }
    }
  }
}

TEST(RunEffects, RunsOfNearlyLowerRankThanTheModesAskedForKeepTheirRankAsNumpy) {
  // Five distinct runs, six times each, moved by 1e-9 (below the Gram matrix's rounding): all but
  // 4 of the 8 modes asked for are rounding noise, which the leading-eigenpair solver must still
  // converge (its subspace is 17 of the 30 runs' dimensions) and the fit must drop; it keeps
  // numpy's SVD's 4 leading. The 4 explain every component, so the leftover variances are all at
  // their floor (1e-6) and the correction's information matrix is ill-conditioned: neither is
  // compared here (the other numpy case compares both).
  const auto& ref = Reference();
  const Eigen::MatrixXd& stacked = ref.matrix("dup_runs");
  const auto segment = static_cast<int>(ref.scalar("effect_segment"));
  const Eigen::Index n = ref.matrix("effect_corrected_2").rows(), runs = stacked.rows() / n;
  std::vector<Eigen::MatrixXd> means;
  for (Eigen::Index r = 0; r + 1 < runs; ++r) {
    means.push_back(SegmentMeans(stacked.middleRows(r * n, n), segment));
  }
  const RunEffectModel model = FitRunEffects(means, segment, 8);
  ASSERT_EQ(model.modes(), 4);
  ExpectClose(model.variances, ref.matrix("dup_variances").transpose(), 1e-10);
  const Eigen::MatrixXd projection = model.directions * model.directions.transpose();
  EXPECT_LT((projection - ref.matrix("dup_projection")).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(RunEffects, TheCorrectionRemovesMostOfAPersistentEffect) {
  // Two shapes with a random multiple each per run, under noise; the correction of a new run
  // must leave less than its raw spread once a few segments have been seen.
  const EffectRuns data = LoadEffectRuns();
  const Eigen::MatrixXd& stacked = data.stacked;
  const int segment = data.segment;
  const Eigen::Index n = data.n, runs = data.runs;
  const RunEffectModel model = FitRunEffects(data.model_means, segment, 2);
  double raw = 0.0, left = 0.0;
  for (Eigen::Index r = 0; r + 1 < runs; ++r) {
    RunEffectCorrection correction(model);
    Eigen::VectorXd out;
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::VectorXd e = stacked.row(r * n + k).transpose();
      correction.Correct(e, out);
      if (k < n / 2) continue;
      const Eigen::VectorXd mean = model.mean.row(k / segment).transpose();
      raw += (e - mean).squaredNorm();
      left += (out - mean).squaredNorm();
    }
  }
  EXPECT_LT(left, 0.25 * raw);
}

/// The correction as written before the posterior was shared: H_j accumulated and factored at
/// every segment's close of every run. Kept as the reference the shared posterior must equal bit
/// for bit.
class CorrectionFactoringEachSegment {
 public:
  explicit CorrectionFactoringEachSegment(const RunEffectModel& model) : model_(model) {
    information_ = model_.variances.cwiseInverse().asDiagonal();
    weighted_ = estimate_ = Eigen::VectorXd::Zero(model_.modes());
    segment_sum_ = Eigen::VectorXd::Zero(model_.channels);
  }
  void Correct(const Eigen::VectorXd& e, Eigen::VectorXd& corrected) {
    const Eigen::Index m = model_.channels;
    const long j = std::min<long>(samples_ / model_.segment_samples, model_.segments() - 1);
    corrected = e - model_.scale.row(j).transpose().cwiseProduct(
                        model_.directions.middleRows(j * m, m) * estimate_);
    segment_sum_ += e;
    ++segment_count_;
    ++samples_;
    if (samples_ % model_.segment_samples != 0) return;
    const long s = (samples_ - 1) / model_.segment_samples;
    if (s >= model_.segments()) return;
    const auto phi = model_.directions.middleRows(s * m, m);
    const Eigen::VectorXd inverse_d = model_.leftover.segment(s * m, m).cwiseInverse();
    const Eigen::VectorXd y = ((segment_sum_ / segment_count_).transpose() - model_.mean.row(s))
                                  .cwiseQuotient(model_.scale.row(s))
                                  .transpose();
    information_.noalias() += phi.transpose() * inverse_d.asDiagonal() * phi;
    weighted_.noalias() += phi.transpose() * inverse_d.cwiseProduct(y);
    estimate_ = information_.llt().solve(weighted_);
    segment_sum_.setZero();
    segment_count_ = 0;
  }

 private:
  const RunEffectModel& model_;
  Eigen::MatrixXd information_;
  Eigen::VectorXd weighted_, estimate_, segment_sum_;
  int segment_count_ = 0;
  long samples_ = 0;
};

TEST(RunEffects, CorrectionsSharingOnePosteriorAreEachCorrectionFactoringItsOwn) {
  const EffectRuns data = LoadEffectRuns();
  const Eigen::Index n = data.n;
  const RunEffectModel model = FitRunEffects(data.model_means, data.segment, 2);
  const auto posterior = std::make_shared<const RunEffectPosterior>(model);
  // Two runs corrected at once through the posterior, then again after a Reset, each against
  // the correction that factors H_j itself at every segment.
  RunEffectCorrection first(posterior), second(posterior);
  Eigen::VectorXd a, b, reference_a, reference_b;
  for (int pass = 0; pass < 2; ++pass) {
    CorrectionFactoringEachSegment reference_first(model), reference_second(model);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::VectorXd e0 = data.stacked.row(k).transpose();
      const Eigen::VectorXd e1 = data.stacked.row(n + k).transpose();
      first.Correct(e0, a);
      second.Correct(e1, b);
      reference_first.Correct(e0, reference_a);
      reference_second.Correct(e1, reference_b);
      ASSERT_TRUE((a.array() == reference_a.array()).all()) << "pass " << pass << " sample " << k;
      ASSERT_TRUE((b.array() == reference_b.array()).all()) << "pass " << pass << " sample " << k;
    }
    EXPECT_TRUE((first.estimate().array() != 0.0).any());
    first.Reset();
    second.Reset();
  }
  EXPECT_THROW(RunEffectCorrection(std::shared_ptr<const RunEffectPosterior>()),
               std::invalid_argument);
}

TEST(RunEffects, BadInputIsAnError) {
  EXPECT_THROW(SegmentMeans(Eigen::MatrixXd::Zero(4, 2), 0), std::invalid_argument);
  std::vector<Eigen::MatrixXd> two(2, Eigen::MatrixXd::Ones(3, 2));
  EXPECT_THROW(FitRunEffects(two, 1, 1), std::invalid_argument);
  std::vector<Eigen::MatrixXd> same(5, Eigen::MatrixXd::Ones(3, 2));
  EXPECT_THROW(FitRunEffects(same, 1, 1), std::invalid_argument);
  std::vector<Eigen::MatrixXd> ragged(5, Eigen::MatrixXd::Ones(3, 2));
  ragged[2] = Eigen::MatrixXd::Ones(4, 2);
  EXPECT_THROW(FitRunEffects(ragged, 1, 1), std::invalid_argument);
}

TEST(TailThreshold, GumbelFitMatchesScipy) {
  const auto& ref = Reference();
  const Eigen::MatrixXd& m = ref.matrix("maxima");
  const std::vector<double> maxima(m.data(), m.data() + m.size());
  const GumbelFit fit = FitGumbel(maxima);
  EXPECT_NEAR(fit.location, ref.scalar("gumbel_location"), 1e-6);
  EXPECT_NEAR(fit.scale, ref.scalar("gumbel_scale"), 1e-6);
  const GumbelFit scipy{ref.scalar("gumbel_location"), ref.scalar("gumbel_scale")};
  EXPECT_NEAR(GumbelThreshold(scipy, 1e-4), ref.scalar("gumbel_threshold_1e-4"), 1e-9);
}

TEST(TailThreshold, ClopperPearsonMatchesScipyBeta) {
  const auto& ref = Reference();
  EXPECT_NEAR(BinomialUpperBound(0, 3000), ref.scalar("clopper_0_3000"), 1e-12);
  EXPECT_NEAR(BinomialUpperBound(3, 1000), ref.scalar("clopper_3_1000"), 1e-12);
  EXPECT_EQ(BinomialUpperBound(10, 10), 1.0);
  // The closed form with no event: 1 - 0.05^(1/n).
  EXPECT_NEAR(BinomialUpperBound(0, 3000), 1.0 - std::pow(0.05, 1.0 / 3000.0), 1e-15);
  EXPECT_THROW(BinomialUpperBound(4, 3), std::invalid_argument);
  EXPECT_THROW(GumbelThreshold({}, 0.0), std::invalid_argument);
  EXPECT_THROW(FitGumbel(std::vector<double>(20, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::detect
