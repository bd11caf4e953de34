// Measurement-resolution regularization: Sigma + diag(r^2) via the augmented SVD, against numpy,
// closed forms, and the paper's algorithm when r = 0.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "detect/block_detector.h"
#include "detect/resolution_regularization.h"
#include "scipy_runner.h"

namespace subfdc::detect {
namespace {

constexpr double kSampleDt = 0.125;

// Smooth maneuver-like columns depth, pitch, roll, yaw sampled every 0.125 s.
Eigen::MatrixXd ManeuverColumns(int n) {
  Eigen::MatrixXd m(n, 4);
  for (int i = 0; i < n; ++i) {
    const double t = kSampleDt * i;
    m.row(i) << 60.0 + 20.0 * std::sin(0.011 * t) + 0.5 * std::cos(0.13 * t),
        -0.05 * std::cos(0.011 * t) + 0.01 * std::sin(0.29 * t),
        0.02 * std::sin(0.021 * t) + 0.003 * std::cos(0.41 * t),
        1.2 * std::sin(0.007 * t) + 0.05 * std::sin(0.17 * t);
  }
  return m;
}

Eigen::VectorXd SampleTimes(int n) {
  return Eigen::VectorXd::LinSpaced(n, 0.0, kSampleDt * (n - 1));
}

DetectorConfig PaperDetectorConfig() {
  DetectorConfig c;
  c.groups = {{"vertical", "stern_plane_jam", {0, 1}}, {"horizontal", "rudder_jam", {2, 3}}};
  return c;
}

std::string Repr(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// numpy's eigvalsh of the correlation matrix of np.cov(a) + diag(r^2), descending.
std::vector<double> NumpyRegularizedEigenvalues(const Eigen::MatrixXd& a,
                                                const Eigen::VectorXd& r) {
  std::string args = "reg_eigvalsh " + std::to_string(a.rows()) + " " + std::to_string(a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) args += " " + Repr(a(i, j));
  }
  for (Eigen::Index j = 0; j < r.size(); ++j) args += " " + Repr(r(j));
  return testing::RunScipy(args);
}

PcaModel RegularizedModel(const Eigen::MatrixXd& a, const Eigen::VectorXd& r) {
  const Eigen::VectorXd no_floor = Eigen::VectorXd::Zero(a.cols());
  const Scaling s = ComputeRegularizedScaling(a, no_floor, r);
  return DecomposeRegularizedBlock(ApplyScaling(a, s), ScaledResolution(r, s));
}

// Column 0 = 1,2,3,4 (variance 5/3), column 1 constant: scales sqrt(5/3 + r0^2) and r1, the
// constant column pinned to mean 5 and deviation 0; a floor above the regularized scale wins.
TEST(ResolutionScaling, ClosedFormAndFloor) {
  Eigen::MatrixXd a(4, 2);
  a << 1, 5, 2, 5, 3, 5, 4, 5;
  const Scaling s =
      ComputeRegularizedScaling(a, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.5, 0.1));
  EXPECT_FALSE(s.zero_scale);
  EXPECT_DOUBLE_EQ(s.mean(1), 5.0);
  EXPECT_EQ(s.stddev(1), 0.0);
  EXPECT_NEAR(s.scale(0), std::sqrt(5.0 / 3.0 + 0.25), 1e-15);
  EXPECT_DOUBLE_EQ(s.scale(1), 0.1);
  const Eigen::Vector2d d = ScaledResolution(Eigen::Vector2d(0.5, 0.1), s);
  EXPECT_NEAR(d(0), 0.5 / std::sqrt(5.0 / 3.0 + 0.25), 1e-15);
  EXPECT_DOUBLE_EQ(d(1), 1.0);

  const Scaling floored =
      ComputeRegularizedScaling(a, Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(0.5, 0.0));
  EXPECT_DOUBLE_EQ(floored.scale(0), 3.0);
  EXPECT_TRUE(floored.zero_scale);  // Constant column, no floor, no resolution.
  EXPECT_THROW(ScaledResolution(Eigen::Vector2d(0.5, 0.0), floored), std::invalid_argument);
}

TEST(ResolutionScaling, RejectsBadInput) {
  const Eigen::MatrixXd a = ManeuverColumns(5).leftCols(2);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  EXPECT_THROW(ComputeRegularizedScaling(a, zero, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(ComputeRegularizedScaling(a, zero, Eigen::Vector2d(0.0, -1e-3)),
               std::invalid_argument);
  EXPECT_THROW(ComputeRegularizedScaling(a, zero, Eigen::Vector2d(NAN, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(DecomposeRegularizedBlock(a, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(DecomposeRegularizedBlock(a, Eigen::Vector2d(-1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(DecomposeRegularizedBlock(a.topRows(1), zero), std::invalid_argument);
  try {
    ComputeRegularizedScaling(a, zero, Eigen::Vector2d(0.0, -1e-3));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution[1]"), std::string::npos) << e.what();
  }
}

// The squared singular values of [A_scaled / sqrt(n - 1); diag(r / s)] are the eigenvalues of the
// regularized correlation matrix, computed independently by numpy from np.cov(A) + diag(r^2).
TEST(ResolutionPca, AugmentedSvdEigenvaluesMatchNumpyEigvalsh) {
  struct Case {
    std::string name;
    Eigen::MatrixXd a;
    Eigen::VectorXd r;
  };
  std::vector<Case> cases;
  const Eigen::MatrixXd m = ManeuverColumns(17);
  cases.push_back({"two columns", m.leftCols(2), Eigen::Vector2d(0.05, 2e-3)});
  cases.push_back({"four columns, some r = 0", m, Eigen::Vector4d(0.3, 0.0, 1e-3, 0.0)});
  // Nearly collinear: pitch = 0.5 depth + a 1e-7 wiggle; unregularized, the small eigenvalue is
  // ~1e-14 and Eq. (4) divides by it.
  Eigen::MatrixXd collinear(17, 2);
  for (int i = 0; i < 17; ++i) {
    const double t = kSampleDt * i;
    collinear.row(i) << std::sin(0.3 * t), 0.5 * std::sin(0.3 * t) + 1e-7 * std::cos(2.1 * t);
  }
  cases.push_back({"nearly collinear", collinear, Eigen::Vector2d(1e-2, 1e-2)});
  Eigen::MatrixXd with_constant = m.leftCols(3);
  with_constant.col(1).setConstant(-0.05);
  cases.push_back({"zero-variance column", with_constant, Eigen::Vector3d(0.1, 1e-3, 1e-4)});

  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const PcaModel model = RegularizedModel(c.a, c.r);
    const std::vector<double> ref = NumpyRegularizedEigenvalues(c.a, c.r);
    ASSERT_EQ(ref.size(), static_cast<std::size_t>(c.a.cols()));
    for (std::size_t k = 0; k < ref.size(); ++k) {
      const double ours = model.singular_values(k) * model.singular_values(k);
      EXPECT_NEAR(ours, ref[k], 1e-9 * std::abs(ref[k])) << "eigenvalue " << k;
    }
    EXPECT_EQ(model.n_obsv, c.a.rows() + c.a.cols());
    EXPECT_EQ(NumericalRank(model), c.a.cols());
    EXPECT_NEAR(
        (model.v.transpose() * model.v - Eigen::MatrixXd::Identity(c.a.cols(), c.a.cols())).norm(),
        0.0, 1e-13);
  }
}

// With d = 0 the augmented matrix only adds zero rows: the same spectrum as Eq. (2).
TEST(ResolutionPca, ZeroResolutionHasTheUnregularizedSpectrum) {
  const Eigen::MatrixXd a = ManeuverColumns(17);
  const Scaling s = ComputeScaling(a, Eigen::Vector4d::Zero());
  const PcaModel plain = DecomposeBlock(ApplyScaling(a, s));
  const PcaModel zero = DecomposeRegularizedBlock(ApplyScaling(a, s), Eigen::Vector4d::Zero());
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(zero.singular_values(k), plain.singular_values(k),
                1e-12 * plain.singular_values(k));
    EXPECT_NEAR(std::abs(zero.v.col(k).dot(plain.v.col(k))), 1.0, 1e-10);
  }
}

void ExpectSameBits(const DetectionRun& a, const DetectionRun& b) {
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    ASSERT_EQ(a.blocks[k].groups.size(), b.blocks[k].groups.size());
    EXPECT_EQ(a.blocks[k].decision.kind, b.blocks[k].decision.kind);
    for (std::size_t g = 0; g < a.blocks[k].groups.size(); ++g) {
      const GroupBlockResult& x = a.blocks[k].groups[g];
      const GroupBlockResult& y = b.blocks[k].groups[g];
      EXPECT_EQ(x.status, y.status);
      EXPECT_EQ(x.t2_sum, y.t2_sum);  // std::optional<double>: exact equality of the doubles.
      EXPECT_EQ(x.threshold, y.threshold);
      ASSERT_EQ(x.row_t2.size(), y.row_t2.size());
      for (Eigen::Index i = 0; i < x.row_t2.size(); ++i) EXPECT_EQ(x.row_t2(i), y.row_t2(i));
    }
  }
  EXPECT_EQ(a.detection.has_value(), b.detection.has_value());
}

// r = 0 (explicitly, or on one group's columns only) is the paper's algorithm bit for bit,
// including the near-singular blocks where any reordering of the arithmetic would show.
TEST(ResolutionDetector, ZeroResolutionReproducesThePaperBitForBit) {
  Eigen::MatrixXd basis = ManeuverColumns(340);
  basis.middleRows(170, 68).rowwise() = basis.row(170);
  basis.middleRows(170, 68).col(0).array() += 1e-9 * Eigen::ArrayXd::LinSpaced(68, 0.0, 1.0).sin();
  Eigen::MatrixXd real = basis;
  for (int i = 100; i < 340; ++i) real(i, 0) += 1e-3 * (i - 100);
  real.col(3).array() += 1e-6;
  const DetectorConfig paper = PaperDetectorConfig();
  const DetectionRun reference = DetectAll(basis, real, SampleTimes(340), paper);

  DetectorConfig zero = paper;
  zero.resolution = Eigen::Vector4d::Zero();
  ExpectSameBits(reference, DetectAll(basis, real, SampleTimes(340), zero));

  DetectorConfig horizontal_only = paper;
  horizontal_only.resolution = Eigen::Vector4d(0.0, 0.0, 1e-3, 1e-3);
  const DetectionRun mixed = DetectAll(basis, real, SampleTimes(340), horizontal_only);
  bool horizontal_changed = false;
  for (std::size_t k = 0; k < reference.blocks.size(); ++k) {
    const GroupBlockResult& x = reference.blocks[k].groups[0];
    const GroupBlockResult& y = mixed.blocks[k].groups[0];
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.t2_sum, y.t2_sum);
    horizontal_changed |= reference.blocks[k].groups[1].t2_sum != mixed.blocks[k].groups[1].t2_sum;
  }
  EXPECT_TRUE(horizontal_changed);  // The regularized group did take the other path.
}

// The paper's algorithm cannot scale a constant basis column; with r > 0 the block is decided.
TEST(ResolutionDetector, ZeroVarianceColumnWithResolutionIsDecided) {
  Eigen::MatrixXd basis = ManeuverColumns(170);
  basis.col(1).setConstant(-0.05);
  basis.topRows(34).rowwise() = basis.row(0);  // First two blocks: every column constant.
  DetectorConfig config = PaperDetectorConfig();
  const DetectionRun plain = DetectAll(basis, basis, SampleTimes(170), config);
  EXPECT_EQ(plain.blocks[0].groups[0].status, GroupStatus::kZeroVariance);
  EXPECT_EQ(plain.blocks[4].groups[0].status, GroupStatus::kZeroVariance);

  config.resolution = Eigen::Vector4d(0.003, 1.7e-4, 1.7e-4, 1.7e-4);
  const DetectionRun regularized = DetectAll(basis, basis, SampleTimes(170), config);
  for (const BlockResult& b : regularized.blocks) {
    for (const GroupBlockResult& g : b.groups) {
      EXPECT_EQ(g.status, GroupStatus::kOk);
      ASSERT_TRUE(g.t2_sum.has_value());
      EXPECT_TRUE(std::isfinite(*g.t2_sum));
      EXPECT_TRUE(g.row_t2.allFinite());
    }
    EXPECT_EQ(b.decision.kind, DecisionKind::kNone);
  }
  // A real vehicle 1 m deep of the constant basis is far beyond the resolution: detected.
  Eigen::MatrixXd real = basis;
  real.col(0).array() += 1.0;
  const DetectionRun moved = DetectAll(basis, real, SampleTimes(170), config);
  ASSERT_TRUE(moved.detection.has_value());
  EXPECT_EQ(moved.detection->block_index, 0);
  EXPECT_EQ(moved.detection->fault_class, "stern_plane_jam");
}

// Near steady state the basis spread is round-off-sized; a real vehicle 1e-7 m away is "detected"
// by the paper's statistic but not once the 3 mm resolution is in the covariance, while a real
// fault still is.
TEST(ResolutionDetector, RoundOffDifferencesAreNoLongerDetectedButFaultsAre) {
  Eigen::MatrixXd basis(68, 4);
  for (int i = 0; i < 68; ++i) {
    const double t = kSampleDt * i;
    basis.row(i) << 60.0 + 1e-9 * std::sin(0.7 * t), 1e-10 * std::cos(0.5 * t),
        1e-11 * std::sin(0.3 * t), 0.3 + 1e-10 * std::cos(0.9 * t);
  }
  Eigen::MatrixXd real = basis;
  real.col(0).array() += 1e-7;
  real.col(1).array() += 1e-8;
  DetectorConfig config = PaperDetectorConfig();
  const DetectionRun plain = DetectAll(basis, real, SampleTimes(68), config);
  ASSERT_TRUE(plain.detection.has_value());  // The premise: round-off is "detected".

  config.resolution = Eigen::Vector4d(0.003, 1.7e-4, 1.7e-4, 1.7e-4);
  const DetectionRun regularized = DetectAll(basis, real, SampleTimes(68), config);
  EXPECT_FALSE(regularized.detection.has_value());
  for (const BlockResult& b : regularized.blocks) EXPECT_EQ(b.decision.kind, DecisionKind::kNone);

  const Eigen::MatrixXd maneuver = ManeuverColumns(400);
  Eigen::MatrixXd faulty = maneuver;
  for (int i = 200; i < 400; ++i) {
    const double dt = kSampleDt * (i - 200);
    faulty(i, 0) += 0.02 * dt * dt;
    faulty(i, 1) += 0.001 * dt;
  }
  const DetectionRun fault = DetectAll(maneuver, faulty, SampleTimes(400), config);
  ASSERT_TRUE(fault.detection.has_value());
  EXPECT_EQ(fault.detection->fault_class, "stern_plane_jam");
  EXPECT_GE(fault.detection->t_s, kSampleDt * 200);
}

TEST(ResolutionDetector, ConfigRejectsBadResolution) {
  DetectorConfig config = PaperDetectorConfig();
  config.resolution = Eigen::Vector3d::Zero();
  EXPECT_THROW(config.Validate(4), std::invalid_argument);
  config.resolution = Eigen::Vector4d(0.0, 0.0, -1.0, 0.0);
  try {
    config.Validate(4);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution[2] = -1"), std::string::npos) << e.what();
  }
  config.resolution = Eigen::Vector4d(0.0, INFINITY, 0.0, 0.0);
  EXPECT_THROW(BlockEvaluator(config, 4), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::detect
