// A prepared basis block evaluates new blocks exactly as BlockEvaluator does.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detect/basis_block_model.h"
#include "detect/block_evaluator.h"

namespace subfdc::detect {
namespace {

DetectorConfig TwoGroups(ComponentSelection components) {
  DetectorConfig c;
  c.n_obsv = 17;
  c.components = components;
  c.groups = {{"vertical", "stern_plane_jam", {0, 1}}, {"horizontal", "rudder_jam", {4, 5, 6}}};
  return c;
}

// Smooth trends plus small noise; `shift` moves some columns of the new block off the basis.
Eigen::MatrixXd Block(std::mt19937_64& rng, double noise, double shift) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd b(17, 8);
  for (int i = 0; i < 17; ++i) {
    for (int j = 0; j < 8; ++j) b(i, j) = std::sin(0.1 * i * (j + 1)) + noise * normal(rng);
  }
  b.col(1).array() += shift;
  b.col(5).array() += 0.5 * shift * Eigen::ArrayXd::LinSpaced(17, 0.0, 1.0);
  return b;
}

void ExpectSameAsBlockEvaluator(const DetectorConfig& config) {
  const BlockEvaluator reference(config, 8);
  const BasisModelEvaluator prepared(config, 8);
  BlockWorkspace workspace = prepared.MakeWorkspace();
  Decision decision;
  std::mt19937_64 rng(5);
  int faults = 0, none = 0, undecidable = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::MatrixXd basis = Block(rng, 0.01, 0.0);
    const BasisBlockModel model = prepared.Prepare(basis);
    for (const double shift : {0.0, 0.002, 0.05, 1.0, 10.0}) {
      const Eigen::MatrixXd other = Block(rng, 0.01, shift);
      const BlockResult r = reference.Evaluate(basis, other);
      prepared.Evaluate(model, other, workspace, decision);
      ASSERT_EQ(decision.kind, r.decision.kind);
      ASSERT_EQ(decision.group, r.decision.group);
      ASSERT_EQ(decision.fault_class, r.decision.fault_class);
      for (std::size_t g = 0; g < r.groups.size(); ++g) {
        ASSERT_EQ(workspace.results[g].status, r.groups[g].status);
        ASSERT_EQ(workspace.results[g].n_var, r.groups[g].n_var);
        ASSERT_EQ(workspace.results[g].t2_sum, r.groups[g].t2_sum);  // Bit for bit.
        ASSERT_EQ(workspace.results[g].threshold, r.groups[g].threshold);
      }
      faults += decision.kind == DecisionKind::kFault;
      none += decision.kind == DecisionKind::kNone;
      undecidable += decision.kind == DecisionKind::kUndecidable;
    }
  }
  EXPECT_GT(faults, 0) << none << " none, " << undecidable << " undecidable";
  EXPECT_GT(none, 0);
}

TEST(BasisModelEvaluator, EqualsBlockEvaluatorWithFixedComponents) {
  ExpectSameAsBlockEvaluator(TwoGroups(FixedComponents{2}));
}

TEST(BasisModelEvaluator, EqualsBlockEvaluatorWithParallelAnalysis) {
  ExpectSameAsBlockEvaluator(TwoGroups(ParallelAnalysis{20, 3}));
}

TEST(BasisModelEvaluator, ConstantBasisColumnIsZeroVarianceAndUndecidable) {
  const DetectorConfig config = TwoGroups(FixedComponents{2});
  const BasisModelEvaluator prepared(config, 8);
  std::mt19937_64 rng(1);
  Eigen::MatrixXd basis = Block(rng, 0.01, 0.0);
  basis.col(0).setConstant(60.0);
  const BasisBlockModel model = prepared.Prepare(basis);
  EXPECT_EQ(model.groups[0].status, GroupStatus::kZeroVariance);
  BlockWorkspace workspace = prepared.MakeWorkspace();
  Decision decision;
  prepared.Evaluate(model, Block(rng, 0.01, 1.0), workspace, decision);
  EXPECT_EQ(decision.kind, DecisionKind::kUndecidable);
  EXPECT_EQ(decision.kind,
            BlockEvaluator(config, 8).Evaluate(basis, Block(rng, 0.01, 1.0)).decision.kind);
}

TEST(BasisModelEvaluator, WrongBlockShapeIsRejected) {
  const BasisModelEvaluator prepared(TwoGroups(FixedComponents{2}), 8);
  EXPECT_THROW(prepared.Prepare(Eigen::MatrixXd::Zero(16, 8)), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::detect
