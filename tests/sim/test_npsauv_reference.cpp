// The right-hand side in speed mode (a) against 50 derivative vectors of an independent
// implementation (tests/data/xdot_vectors.csv, described in tests/data/README.md).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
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

}  // namespace
}  // namespace subfdc::sim
