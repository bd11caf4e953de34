// The right-hand side in speed mode (a) against 50 derivative vectors of an independent
// implementation (tests/data/xdot_vectors.csv, described in tests/data/README.md).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sim/full_surge_dynamics.h"
#include "sim/vehicle_definition.h"

namespace subfdc::sim {
namespace {

struct ReferenceRow {
  FullSurgeState x;
  FullSurgeInput ui;
  FullSurgeState x_dot;
};

std::vector<ReferenceRow> LoadReferenceRows() {
  std::ifstream in(std::string(SUBFDC_TEST_DATA_DIR) + "/xdot_vectors.csv");
  EXPECT_TRUE(in.good());
  std::string line;
  std::getline(in, line);  // header
  std::vector<ReferenceRow> rows;
  while (std::getline(in, line)) {
    std::vector<double> values;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) values.push_back(std::stod(cell));
    EXPECT_EQ(values.size(), 17u + 5u + 17u + 1u);
    ReferenceRow row;
    for (int i = 0; i < 17; ++i) row.x(i) = values[i];
    for (int i = 0; i < 5; ++i) row.ui(i) = values[17 + i];
    for (int i = 0; i < 17; ++i) row.x_dot(i) = values[22 + i];
    rows.push_back(row);
  }
  return rows;
}

TEST(NpsAuvReference, FullSurgeDerivativeMatchesEveryComponent) {
  const auto rows = LoadReferenceRows();
  ASSERT_EQ(rows.size(), 50u);
  const NpsAuvModel model(NpsAuv2Definition());
  double worst = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const FullSurgeState x_dot = FullSurgeDerivative(model, rows[k].x, rows[k].ui);
    for (int i = 0; i < 17; ++i) {
      const double expected = rows[k].x_dot(i);
      const double error = std::abs(x_dot(i) - expected) / std::max(std::abs(expected), 1e-300);
      worst = std::max(worst, error);
      EXPECT_LE(error, 1e-9) << "row " << k << " component " << i << ": got " << x_dot(i)
                             << ", reference " << expected;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

// The strip integral as the reference writes it, one station at a time.
Vector6 CrossFlowDragStationByStation(const VehicleDefinition& b, const Vector6& nu) {
  const double v = nu(1), w = nu(2), q = nu(4), r = nu(5);
  const double dx = b.length_m / b.strip_count;
  double cy = 0.0, cz = 0.0, cm = 0.0, cn = 0.0;
  for (int i = 0; i <= b.strip_count; ++i) {
    const double x = -b.length_m / 2.0 + i * dx;
    const double v_local = v + x * r;
    const double w_local = w - x * q;
    const double flow = std::sqrt(v_local * v_local + w_local * w_local) + 1e-6;
    const double drag = b.cd_y * b.mean_height_m * v_local * v_local +
                        b.cd_z * b.mean_breadth_m * w_local * w_local;
    cy += drag / flow * v_local;
    cz += drag / flow * w_local;
    cm += drag / flow * (w + x * q) * x;
    cn += drag / flow * v_local * x;
  }
  const double half_rho = kSeaWaterDensity / 2.0;
  Vector6 tau;
  tau << 0.0, -half_rho * (cy * dx), -half_rho * (cz * dx), 0.0, -half_rho * (cm * dx),
      -half_rho * (cn * dx);
  return tau;
}

// The model takes the stations two at a time; with an odd and an even number of stations
// (strip_count 10, 7 and 1) its sums must be the station-by-station loop's, bit for bit.
// Kinematics is written out row by row with the grouping of Eigen's 3 x 3 matrix-vector product;
// it must equal the matrix form it replaced, bit for bit, over random attitudes and velocities.
TEST(NpsAuvReference, KinematicsEqualsTheMatrixFormExactly) {
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), rate(-3.0, 3.0);
  for (int n = 0; n < 20000; ++n) {
    const double phi = angle(random), theta = angle(random), psi = 2.0 * angle(random);
    Vector6 nu;
    for (int i = 0; i < 6; ++i) nu(i) = rate(random);
    const double cphi = std::cos(phi), sphi = std::sin(phi), cth = std::cos(theta),
                 sth = std::sin(theta), cpsi = std::cos(psi), spsi = std::sin(psi);
    Eigen::Matrix3d rotation;
    rotation << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,
        spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,  //
        -sth, cth * sphi, cth * cphi;
    Eigen::Matrix3d angular;
    angular << 1.0, sphi * sth / cth, cphi * sth / cth,  //
        0.0, cphi, -sphi,                                //
        0.0, sphi / cth, cphi / cth;
    Vector6 expected;
    expected << rotation * nu.head<3>(), angular * nu.tail<3>();
    const EulerTrigonometry angles(phi, theta, psi);
    const Vector6 got = NpsAuvModel::Kinematics(angles, nu);
    for (int i = 0; i < 6; ++i) ASSERT_EQ(got(i), expected(i)) << "draw " << n << ", row " << i;
    ASSERT_EQ(NpsAuvModel::DepthRate(EulerTrigonometry(phi, theta, 0.0), nu), expected(2));
  }
}

TEST(NpsAuvReference, CrossFlowDragEqualsTheStationByStationSumExactly) {
  for (const int strips : {10, 7, 1}) {
    VehicleDefinition vehicle = NpsAuv2Definition();
    vehicle.strip_count = strips;
    const NpsAuvModel model(vehicle);
    for (const auto& row : LoadReferenceRows()) {
      Vector6 nu = row.x.head<6>();
      nu(4) += 0.01;  // Pitch and yaw rates make every station's flow different.
      nu(5) -= 0.02;
      const Vector6 expected = CrossFlowDragStationByStation(vehicle, nu);
      const Vector6 got = model.CrossFlowDrag(nu);
      for (int i = 0; i < 6; ++i) EXPECT_EQ(got(i), expected(i)) << strips << " strips, row " << i;
    }
  }
}

}  // namespace
}  // namespace subfdc::sim
