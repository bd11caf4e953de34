#include <gtest/gtest.h>

#include <stdexcept>

#include "detect/classify.h"

namespace subfdc::detect {
namespace {

GroupBlockResult Group(double t2_sum, double threshold) {
  GroupBlockResult r;
  r.n_var = 2;
  r.t2_sum = t2_sum;
  r.threshold = threshold;
  r.exceeded = t2_sum > threshold;
  return r;
}

const std::vector<VariableGroup> kGroups = {{"vertical", "stern_plane_jam", {0, 1}},
                                            {"horizontal", "rudder_jam", {2, 3}}};

TEST(Classify, NoneExceeds) {
  const Decision d = Classify({Group(10, 20), Group(19.9, 20)}, kGroups);
  EXPECT_EQ(d.kind, DecisionKind::kNone);
  EXPECT_EQ(d.group, -1);
}

TEST(Classify, ExactlyOneExceeds) {
  Decision d = Classify({Group(25, 20), Group(5, 20)}, kGroups);
  EXPECT_EQ(d.kind, DecisionKind::kFault);
  EXPECT_EQ(d.fault_class, "stern_plane_jam");
  d = Classify({Group(5, 20), Group(20.001, 20)}, kGroups);
  EXPECT_EQ(d.fault_class, "rudder_jam");
  EXPECT_EQ(d.group, 1);
  // Equal to the threshold is not over it.
  EXPECT_EQ(Classify({Group(20, 20), Group(5, 20)}, kGroups).kind, DecisionKind::kNone);
}

// Equal thresholds: the larger statistic wins (the paper's rule).
TEST(Classify, BothExceedEqualThresholds) {
  EXPECT_EQ(Classify({Group(30, 20), Group(40, 20)}, kGroups).fault_class, "rudder_jam");
  EXPECT_EQ(Classify({Group(41, 20), Group(40, 20)}, kGroups).fault_class, "stern_plane_jam");
}

// Unequal thresholds: the margin decides, even against the larger raw statistic.
TEST(Classify, BothExceedUnequalThresholdsUsesMargin) {
  // Vertical: 30 - 10 = 20; horizontal: 40 - 35 = 5. The raw comparison would say rudder.
  const Decision d = Classify({Group(30, 10), Group(40, 35)}, kGroups);
  EXPECT_EQ(d.kind, DecisionKind::kFault);
  EXPECT_EQ(d.fault_class, "stern_plane_jam");
}

TEST(Classify, TieAndUndefinedAreUndecidable) {
  EXPECT_EQ(Classify({Group(30, 20), Group(30, 20)}, kGroups).kind, DecisionKind::kUndecidable);
  GroupBlockResult undefined;
  undefined.status = GroupStatus::kZeroVariance;
  undefined.n_var = 2;
  undefined.threshold = 20;
  EXPECT_EQ(Classify({Group(99, 20), undefined}, kGroups).kind, DecisionKind::kUndecidable);
  EXPECT_EQ(Classify({undefined, Group(1, 20)}, kGroups).kind, DecisionKind::kUndecidable);
  EXPECT_THROW(Classify({Group(1, 2)}, kGroups), std::invalid_argument);
}

TEST(Classify, ThreeGroupsLargestMargin) {
  std::vector<VariableGroup> groups = kGroups;
  groups.push_back({"speed", "speed_sensor_loss", {4}});
  const Decision d = Classify({Group(25, 20), Group(5, 20), Group(18, 10)}, groups);
  EXPECT_EQ(d.fault_class, "speed_sensor_loss");
  EXPECT_EQ(d.group, 2);
}

}  // namespace
}  // namespace subfdc::detect
