#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "detect/detector_config.h"

namespace subfdc::detect {
namespace {

DetectorConfig Good() {
  DetectorConfig c;
  c.groups = {{"vertical", "stern_plane_jam", {0, 1}}, {"horizontal", "rudder_jam", {2, 3}}};
  return c;
}

// Validate must throw a message naming `field` and `value`.
void ExpectRejected(const DetectorConfig& c, const std::string& field, const std::string& value,
                    int n_columns = 4) {
  try {
    c.Validate(n_columns);
    ADD_FAILURE() << "accepted; expected rejection of " << field;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(DetectorConfig, DefaultsWithGroupsAreValid) {
  EXPECT_NO_THROW(Good().Validate(4));
  DetectorConfig pa = Good();
  pa.components = ParallelAnalysis{};
  EXPECT_NO_THROW(pa.Validate(4));
}

TEST(DetectorConfig, RejectsEachBrokenRule) {
  DetectorConfig c = Good();
  c.n_obsv = 2;
  ExpectRejected(c, "n_obsv", "2");  // n_obsv <= n_var.
  c = Good();
  c.n_obsv = 1;
  ExpectRejected(c, "n_obsv", "1");
  c = Good();
  c.groups[0].columns = {0, 1, 2, 3};
  c.n_obsv = 4;
  c.components = FixedComponents{1};
  ExpectRejected(c, "n_obsv", "4");  // Not above the group's 4 columns.
  for (double alpha : {0.0, 1.0, -0.5, 2.0}) {
    c = Good();
    c.alpha = alpha;
    ExpectRejected(c, "alpha", "");
  }
  c = Good();
  c.components = FixedComponents{3};
  ExpectRejected(c, "n_var", "3");  // More than the group's 2 columns.
  c = Good();
  c.components = FixedComponents{0};
  ExpectRejected(c, "n_var", "0");
  c = Good();
  c.components = ParallelAnalysis{0, 1};
  ExpectRejected(c, "num_matrices", "0");
  c = Good();
  c.groups.clear();
  ExpectRejected(c, "groups", "[]");
  c = Good();
  c.groups[1].columns.clear();
  ExpectRejected(c, "groups[1].columns", "[]");
  c = Good();
  c.groups[1].columns = {2, 4};
  ExpectRejected(c, "groups[1].columns", "4");
  c = Good();
  c.groups[1].columns = {-1};
  ExpectRejected(c, "groups[1].columns", "-1");
  c = Good();
  c.groups[0].columns = {1, 1};
  ExpectRejected(c, "groups[0].columns", "1");
  c = Good();
  c.groups[1].name = "vertical";
  ExpectRejected(c, "groups[1].name", "vertical");
  c = Good();
  c.groups[0].fault_class = "";
  ExpectRejected(c, "groups[0].fault_class", "");
  c = Good();
  c.std_floor = Eigen::Vector3d::Zero();
  ExpectRejected(c, "std_floor", "3");
  c = Good();
  c.std_floor = Eigen::Vector4d(0, 0, -1, 0);
  ExpectRejected(c, "std_floor[2]", "-1");
  c = Good();
  c.first_block_start = -3;
  ExpectRejected(c, "first_block_start", "-3");
}

TEST(DetectorConfig, OverlappingGroupsAndThreeGroupsAreAllowed) {
  DetectorConfig c = Good();
  c.groups.push_back({"mixed", "other", {0, 3}});
  EXPECT_NO_THROW(c.Validate(4));
}

}  // namespace
}  // namespace subfdc::detect
