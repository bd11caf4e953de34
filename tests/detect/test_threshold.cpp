#include <gtest/gtest.h>

#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "detect/threshold.h"
#include "scipy_runner.h"

namespace subfdc::detect {
namespace {

struct Case {
  int d1, d2;
  double alpha;
};

const std::vector<Case> kCases = {{1, 10, 0.05}, {2, 15, 0.05}, {1, 10, 0.01},
                                  {2, 15, 0.01}, {2, 60, 0.05}, {4, 13, 0.001},
                                  {8, 9, 0.5},   {1, 1, 0.05},  {3, 200, 0.2}};

std::string Args() {
  std::string args = "f_isf";
  for (const Case& c : kCases) {
    args += " " + std::to_string(c.d1) + " " + std::to_string(c.d2) + " " + std::to_string(c.alpha);
  }
  return args;
}

// Eq. (7)'s F quantile against scipy.stats.f.isf, then the whole of Eq. (7) and Eq. (6) built by
// hand from scipy's quantile.
TEST(Threshold, MatchesScipyFQuantileAndEquations6And7) {
  const std::vector<double> f = testing::RunScipy(Args());
  ASSERT_EQ(f.size(), kCases.size());
  for (std::size_t i = 0; i < kCases.size(); ++i) {
    const Case& c = kCases[i];
    const int n_var = c.d1, n_obsv = c.d1 + c.d2;
    const double ours = boost::math::quantile(
        boost::math::complement(boost::math::fisher_f_distribution<>(c.d1, c.d2), c.alpha));
    EXPECT_NEAR(ours, f[i], 1e-12 * f[i]) << c.d1 << " " << c.d2 << " " << c.alpha;
    const double n = n_obsv, p = n_var;
    const double expected_t2 = p * (n - 1) * (n + 1) / (n * (n - p)) * f[i];
    EXPECT_NEAR(T2Threshold(n_var, n_obsv, c.alpha), expected_t2, 1e-12 * expected_t2);
    EXPECT_NEAR(SummaryThreshold(n_var, n_obsv, c.alpha), n * std::log(expected_t2),
                1e-12 * std::abs(n * std::log(expected_t2)) + 1e-12);
  }
}

// The paper's B.1 setting by hand: n_var = 2, n_obsv = 17, alpha = 0.05.
// F_0.05(2, 15) = 3.6823203436732412 (scipy); factor 2 * 16 * 18 / (17 * 15) = 576 / 255.
TEST(Threshold, PaperSettingByHand) {
  const double t2 = 576.0 / 255.0 * 3.6823203436732412;
  EXPECT_NEAR(T2Threshold(2, 17, 0.05), t2, 1e-12 * t2);
  EXPECT_NEAR(SummaryThreshold(2, 17, 0.05), 17.0 * std::log(t2), 1e-11);
}

TEST(Threshold, SmallerAlphaGivesLargerThreshold) {
  EXPECT_GT(T2Threshold(2, 17, 0.01), T2Threshold(2, 17, 0.05));
}

TEST(Threshold, RejectsBadArguments) {
  EXPECT_THROW(T2Threshold(0, 17, 0.05), std::invalid_argument);
  EXPECT_THROW(T2Threshold(2, 2, 0.05), std::invalid_argument);
  EXPECT_THROW(T2Threshold(3, 2, 0.05), std::invalid_argument);
  for (double alpha : {0.0, 1.0, -0.1, 1.5, std::nan("")}) {
    EXPECT_THROW(T2Threshold(2, 17, alpha), std::invalid_argument) << alpha;
  }
  try {
    T2Threshold(2, 2, 0.05);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n_obsv = 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace subfdc::detect
