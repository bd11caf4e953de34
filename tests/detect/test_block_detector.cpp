#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "detect/block_detector.h"
#include "detect/threshold.h"

namespace subfdc::detect {
namespace {

constexpr double kDt = 0.125;

// Smooth maneuver-like columns depth, pitch, roll, yaw sampled every 0.125 s.
Eigen::MatrixXd Maneuver(int n) {
  Eigen::MatrixXd m(n, 4);
  for (int i = 0; i < n; ++i) {
    const double t = kDt * i;
    m.row(i) << 60.0 + 20.0 * std::sin(0.011 * t) + 0.5 * std::cos(0.13 * t),
        -0.05 * std::cos(0.011 * t) + 0.01 * std::sin(0.29 * t),
        0.02 * std::sin(0.021 * t) + 0.003 * std::cos(0.41 * t),
        1.2 * std::sin(0.007 * t) + 0.05 * std::sin(0.17 * t);
  }
  return m;
}

Eigen::VectorXd Times(int n) {
  return Eigen::VectorXd::LinSpaced(n, 0.0, kDt * (n - 1));
}

DetectorConfig PaperConfig() {
  DetectorConfig c;
  c.n_obsv = 17;
  c.components = FixedComponents{2};
  c.alpha = 0.05;
  c.groups = {{"vertical", "stern_plane_jam", {0, 1}}, {"horizontal", "rudder_jam", {2, 3}}};
  return c;
}

// A fault that bends depth and pitch away from the basis from sample `at` on.
Eigen::MatrixXd WithVerticalFault(Eigen::MatrixXd m, int at) {
  for (int i = at; i < m.rows(); ++i) {
    const double dt = kDt * (i - at);
    m(i, 0) += 0.02 * dt * dt;
    m(i, 1) += 0.001 * dt;
  }
  return m;
}

void ExpectFinite(const BlockResult& b) {
  EXPECT_TRUE(std::isfinite(b.t_start_s) && std::isfinite(b.t_end_s));
  for (const GroupBlockResult& g : b.groups) {
    if (g.threshold) {
      EXPECT_TRUE(std::isfinite(*g.threshold));
    }
    if (g.t2_sum) {
      EXPECT_TRUE(std::isfinite(*g.t2_sum));
    }
    EXPECT_TRUE(g.row_t2.allFinite());
    EXPECT_EQ(g.t2_sum.has_value(), g.status == GroupStatus::kOk);
  }
}

TEST(DetectAll, NoDetectionBeforeFaultThenCorrectClass) {
  const int n = 8000, fault = 2000;
  const Eigen::MatrixXd basis = Maneuver(n);
  const DetectionRun run =
      DetectAll(basis, WithVerticalFault(basis, fault), Times(n), PaperConfig());
  ASSERT_EQ(run.blocks.size(), static_cast<std::size_t>(n / 17));
  const double threshold = SummaryThreshold(2, 17, 0.05);
  for (const BlockResult& b : run.blocks) {
    ExpectFinite(b);
    for (const GroupBlockResult& g : b.groups) {
      ASSERT_EQ(g.status, GroupStatus::kOk) << b.index;
      EXPECT_DOUBLE_EQ(*g.threshold, threshold);
    }
    if (b.last_sample < fault) {
      EXPECT_EQ(b.decision.kind, DecisionKind::kNone) << b.index;
    }
  }
  ASSERT_TRUE(run.detection.has_value());
  EXPECT_EQ(run.detection->fault_class, "stern_plane_jam");
  EXPECT_GE(run.detection->t_s, kDt * fault);
  const BlockResult& decided = run.blocks[run.detection->block_index];
  EXPECT_DOUBLE_EQ(run.detection->t_s, decided.t_end_s);
  EXPECT_DOUBLE_EQ(decided.t_end_s, kDt * decided.last_sample);
  EXPECT_EQ(decided.decision.kind, DecisionKind::kFault);
  for (int i = 0; i < run.detection->block_index; ++i) {
    EXPECT_NE(run.blocks[i].decision.kind, DecisionKind::kFault);
  }
}

// Identical vehicles: each row T² is in-sample, so sum_i T²_i = (n_obsv - 1) n_var in every block.
TEST(DetectAll, IdenticalDataNeverDetects) {
  const Eigen::MatrixXd basis = Maneuver(1700);
  const DetectionRun run = DetectAll(basis, basis, Times(1700), PaperConfig());
  EXPECT_FALSE(run.detection.has_value());
  for (const BlockResult& b : run.blocks) {
    for (const GroupBlockResult& g : b.groups) EXPECT_NEAR(g.row_t2.sum(), 32.0, 1e-8);
  }
}

TEST(BlockDetector, StreamingEqualsDetectAll) {
  const int n = 3000;
  const Eigen::MatrixXd basis = Maneuver(n), real = WithVerticalFault(basis, 1200);
  const Eigen::VectorXd t = Times(n);
  DetectorConfig config = PaperConfig();
  config.first_block_start = 5;
  const DetectionRun all = DetectAll(basis, real, t, config);
  BlockDetector detector(config, 4);
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    if (auto b = detector.Push(basis.row(i), real.row(i), t(i))) {
      ASSERT_LT(k, all.blocks.size());
      const BlockResult& a = all.blocks[k++];
      EXPECT_EQ(b->index, a.index);
      EXPECT_EQ(b->first_sample, a.first_sample);
      EXPECT_EQ(b->first_sample, 5 + 17 * a.index);
      EXPECT_EQ(b->decision.kind, a.decision.kind);
      for (std::size_t g = 0; g < a.groups.size(); ++g) {
        EXPECT_EQ(b->groups[g].t2_sum, a.groups[g].t2_sum);  // Bit for bit.
        EXPECT_EQ(b->groups[g].row_t2, a.groups[g].row_t2);
      }
    }
  }
  EXPECT_EQ(k, all.blocks.size());
  EXPECT_EQ(k, static_cast<std::size_t>((n - 5) / 17));
  ASSERT_TRUE(detector.first_detection() && all.detection);
  EXPECT_EQ(detector.first_detection()->t_s, all.detection->t_s);
  detector.Reset();
  EXPECT_FALSE(detector.first_detection().has_value());
  EXPECT_EQ(detector.samples_seen(), 0);
}

// Before the maneuver starts the basis is exactly constant. With a zero floor those blocks are
// undecidable (no NaN, no decision) even though the real vehicle differs.
TEST(EdgeCases, ZeroVarianceBlockIsUndecidable) {
  Eigen::MatrixXd basis = Maneuver(170);
  basis.topRows(34).rowwise() = basis.row(0);
  Eigen::MatrixXd real = basis;
  real.topRows(34).array() += 1.0;
  const DetectionRun run = DetectAll(basis, real, Times(170), PaperConfig());
  for (int b = 0; b < 2; ++b) {
    ExpectFinite(run.blocks[b]);
    EXPECT_EQ(run.blocks[b].decision.kind, DecisionKind::kUndecidable);
    EXPECT_EQ(run.blocks[b].groups[0].status, GroupStatus::kZeroVariance);
    EXPECT_TRUE(run.blocks[b].groups[0].threshold.has_value());  // n_var fixed: known.
  }
  EXPECT_EQ(run.blocks[2].decision.kind, DecisionKind::kNone);
  EXPECT_FALSE(run.detection.has_value());
}

// A floor lets a group with one constant column be scaled; with n_var = 1 its statistic is then
// defined, while n_var = 2 exceeds the block's rank of 1 and stays undecidable.
TEST(EdgeCases, StdFloorAndRankDeficiency) {
  Eigen::MatrixXd basis = Maneuver(170);
  basis.col(1).setConstant(-0.05);
  DetectorConfig config = PaperConfig();
  config.std_floor = Eigen::Vector4d(0.01, 1e-4, 1e-4, 1e-4);
  DetectionRun run = DetectAll(basis, basis, Times(170), config);
  for (const BlockResult& b : run.blocks) {
    ExpectFinite(b);
    EXPECT_EQ(b.groups[0].status, GroupStatus::kRankDeficient);
    EXPECT_EQ(b.decision.kind, DecisionKind::kUndecidable);
  }
  config.components = FixedComponents{1};
  run = DetectAll(basis, basis, Times(170), config);
  for (const BlockResult& b : run.blocks) {
    ExpectFinite(b);
    EXPECT_EQ(b.groups[0].status, GroupStatus::kOk);
    EXPECT_EQ(b.decision.kind, DecisionKind::kNone);
  }
}

// Perfectly correlated columns (pitch a multiple of depth) have rank 1 after autoscaling.
TEST(EdgeCases, CollinearColumnsAreRankDeficientForTwoComponents) {
  Eigen::MatrixXd basis = Maneuver(68);
  basis.col(1) = 0.5 * basis.col(0);
  const DetectionRun run = DetectAll(basis, basis, Times(68), PaperConfig());
  for (const BlockResult& b : run.blocks) {
    ExpectFinite(b);
    EXPECT_EQ(b.groups[0].status, GroupStatus::kRankDeficient);
  }
}

// A real row exactly at the basis mean gives T²_i = 0; the sum stays finite via the floor.
TEST(EdgeCases, ZeroRowT2KeepsSumFinite) {
  const Eigen::MatrixXd basis = Maneuver(17);
  Eigen::MatrixXd real = basis;
  real.row(3) = basis.colwise().mean();
  const DetectionRun run = DetectAll(basis, real, Times(17), PaperConfig());
  ASSERT_EQ(run.blocks.size(), 1u);
  ExpectFinite(run.blocks[0]);
  EXPECT_NEAR(run.blocks[0].groups[0].row_t2(3), 0.0, 1e-20);
  EXPECT_LT(*run.blocks[0].groups[0].t2_sum, -600.0);  // One term near ln(DBL_MIN) = -708.
}

TEST(EdgeCases, ParallelAnalysisChoosesPerBlockAndThresholdFollows) {
  DetectorConfig config = PaperConfig();
  config.components = ParallelAnalysis{20, 3};
  const int n = 1700;
  const Eigen::MatrixXd basis = Maneuver(n);
  const DetectionRun a = DetectAll(basis, WithVerticalFault(basis, 800), Times(n), config);
  const DetectionRun b = DetectAll(basis, WithVerticalFault(basis, 800), Times(n), config);
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    ExpectFinite(a.blocks[k]);
    for (std::size_t g = 0; g < 2; ++g) {
      const GroupBlockResult& r = a.blocks[k].groups[g];
      EXPECT_GE(r.n_var, 1);
      EXPECT_LE(r.n_var, 2);
      EXPECT_DOUBLE_EQ(*r.threshold, SummaryThreshold(r.n_var, 17, 0.05));
      EXPECT_EQ(r.n_var, b.blocks[k].groups[g].n_var);
      EXPECT_EQ(r.t2_sum, b.blocks[k].groups[g].t2_sum);
    }
  }
}

TEST(BlockDetector, RejectsBadSamples) {
  BlockDetector d(PaperConfig(), 4);
  const Eigen::RowVector4d row(1, 2, 3, 4);
  EXPECT_THROW(d.Push(Eigen::RowVector3d(1, 2, 3), row, 0.0), std::invalid_argument);
  EXPECT_THROW(d.Push(row, Eigen::RowVector4d(1, std::nan(""), 3, 4), 0.0), std::invalid_argument);
  EXPECT_THROW(d.Push(row, row, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_NO_THROW(d.Push(row, row, 1.0));
  EXPECT_THROW(d.Push(row, row, 1.0), std::invalid_argument);  // Not increasing.
  EXPECT_EQ(d.samples_seen(), 1);
  EXPECT_THROW(DetectAll(Eigen::MatrixXd::Zero(10, 4), Eigen::MatrixXd::Zero(9, 4), Times(10),
                         PaperConfig()),
               std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::detect
