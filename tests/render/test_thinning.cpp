#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

#include "render/render_error.h"
#include "render/thinning.h"

namespace subfdc::render {
namespace {

// n points of a sine over `columns` pixel columns, several periods, amplitude 100 px.
std::vector<Vec2> Sine(std::size_t n, double columns) {
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = columns * static_cast<double>(i) / static_cast<double>(n);
    p[i] = {x, 200 + 100 * std::sin(2 * std::numbers::pi * 7.3 * x / columns)};
  }
  return p;
}

std::map<long, std::pair<double, double>> ColumnExtents(const std::vector<Vec2>& p) {
  std::map<long, std::pair<double, double>> m;
  for (const Vec2& v : p) {
    const long c = static_cast<long>(std::floor(v.x));
    auto [it, inserted] = m.try_emplace(c, v.y, v.y);
    it->second.first = std::min(it->second.first, v.y);
    it->second.second = std::max(it->second.second, v.y);
  }
  return m;
}

// The y range every segment of the polyline covers inside each pixel column it crosses.
std::map<long, std::pair<double, double>> CoveredColumns(const std::vector<Vec2>& p) {
  std::map<long, std::pair<double, double>> m;
  auto cover = [&](long c, double y) {
    auto [it, inserted] = m.try_emplace(c, y, y);
    it->second.first = std::min(it->second.first, y);
    it->second.second = std::max(it->second.second, y);
  };
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Vec2 a = p[i - 1], b = p[i];
    const long c0 = static_cast<long>(std::floor(std::min(a.x, b.x)));
    const long c1 = static_cast<long>(std::floor(std::max(a.x, b.x)));
    for (long c = c0; c <= c1; ++c) {
      // The segment clipped to [c, c + 1): its y at the clipped ends.
      const double x0 = std::max(static_cast<double>(c), std::min(a.x, b.x));
      const double x1 = std::min(static_cast<double>(c + 1), std::max(a.x, b.x));
      for (double x : {x0, x1}) {
        const double t = b.x == a.x ? 0.0 : (x - a.x) / (b.x - a.x);
        cover(c, a.y + t * (b.y - a.y));
      }
      if (b.x == a.x) cover(c, b.y);
    }
  }
  return m;
}

bool IsSubsequence(const std::vector<Vec2>& sub, const std::vector<Vec2>& of) {
  std::size_t j = 0;
  for (const Vec2& v : of) {
    if (j < sub.size() && sub[j].x == v.x && sub[j].y == v.y) ++j;
  }
  return j == sub.size();
}

double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double t = len2 == 0 ? 0 : std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0., 1.);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

TEST(Thinning, SineOfHundredThousandPointsKeepsEveryColumnsMinAndMax) {
  const std::size_t columns = 900;
  const std::vector<Vec2> sine = Sine(100'000, columns);
  const std::vector<Vec2> thin = ThinToPixelColumns(sine);
  EXPECT_LE(thin.size(), 4 * columns);
  EXPECT_GE(thin.size(), 2 * columns);  // first and last of every column differ here
  EXPECT_TRUE(IsSubsequence(thin, sine));
  EXPECT_EQ(ColumnExtents(thin), ColumnExtents(sine));  // exact: the same points are kept
  std::map<long, int> per_column;
  for (const Vec2& v : thin) ++per_column[static_cast<long>(std::floor(v.x))];
  EXPECT_EQ(per_column.size(), columns);
  for (const auto& [c, n] : per_column) EXPECT_LE(n, 4) << "column " << c;
}

TEST(Thinning, ThinnedPolylineCoversTheSameColumnsAndRanges) {
  for (const std::vector<Vec2>& line :
       {Sine(100'000, 900), Sine(20'000, 1100), Sine(3'000, 1000), Sine(500, 1000)}) {
    const std::vector<Vec2> thin = ThinToPixelColumns(line);
    EXPECT_EQ(CoveredColumns(thin), CoveredColumns(line)) << line.size() << " points";
  }
}

TEST(Thinning, KeepsOrderAndFirstLastMinMaxOfARun) {
  // One column: first (0.1, 5), min y 1 at index 2, max y 9 at index 1, last (0.9, 4).
  const std::vector<Vec2> in = {{0.1, 5}, {0.2, 9}, {0.3, 1}, {0.4, 6}, {0.9, 4}, {1.5, 2}};
  const std::vector<Vec2> out = ThinToPixelColumns(in);
  const std::vector<Vec2> expected = {{0.1, 5}, {0.2, 9}, {0.3, 1}, {0.9, 4}, {1.5, 2}};
  ASSERT_EQ(out.size(), expected.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].x, expected[i].x);
    EXPECT_EQ(out[i].y, expected[i].y);
  }
  EXPECT_TRUE(ThinToPixelColumns({}).empty());
  EXPECT_EQ(ThinToPixelColumns({{3.5, 1}}).size(), 1u);
}

TEST(Thinning, SimplificationStaysWithinItsTolerance) {
  const std::vector<Vec2> line = ThinToPixelColumns(Sine(100'000, 900));
  for (double tol : {0.25, 1.0}) {
    const std::vector<Vec2> s = SimplifyPolyline(line, tol);
    ASSERT_GE(s.size(), 2u);
    EXPECT_LT(s.size(), line.size() / 4);
    EXPECT_TRUE(IsSubsequence(s, line));
    EXPECT_EQ(s.front().x, line.front().x);
    EXPECT_EQ(s.back().x, line.back().x);
    double worst = 0;
    for (const Vec2& p : line) {
      double d = INFINITY;
      for (std::size_t i = 1; i < s.size(); ++i)
        d = std::min(d, DistanceToSegment(p, s[i - 1], s[i]));
      worst = std::max(worst, d);
    }
    EXPECT_LE(worst, tol);
  }
  // A straight line becomes its two ends.
  std::vector<Vec2> straight;
  for (int i = 0; i <= 1000; ++i) straight.push_back({i * 0.5, 10 + i * 0.25});
  const std::vector<Vec2> two = SimplifyPolyline(straight, 0.25);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].x, 500.0);
  EXPECT_EQ(SimplifyPolyline(straight, 0.0).size(), 2u);  // collinear points are exactly on it
  EXPECT_THROW(SimplifyPolyline(straight, -1.0), RenderError);
  EXPECT_THROW(SimplifyPolyline(straight, NAN), RenderError);
}

TEST(Thinning, OneMarkerPerOccupiedPixelAtItsCentre) {
  const std::vector<Vec2> in = {{10.2, 5.9}, {10.8, 5.1}, {11.0, 5.5}, {10.5, 6.0}, {-0.5, 2.0}};
  const std::vector<Vec2> out = OnePerPixel(in);
  const std::vector<Vec2> expected = {{10.5, 5.5}, {11.5, 5.5}, {10.5, 6.5}, {-0.5, 2.5}};
  ASSERT_EQ(out.size(), expected.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].x, expected[i].x) << i;
    EXPECT_EQ(out[i].y, expected[i].y) << i;
  }
  // A dense sweep: 10^4 points on a 100 x 50 pixel grid leave one per pixel.
  std::vector<Vec2> dense;
  for (int i = 0; i < 10'000; ++i) dense.push_back({(i % 200) * 0.5, (i / 200) * 1.0});
  EXPECT_EQ(OnePerPixel(dense).size(), 100u * 50u);
}

}  // namespace
}  // namespace subfdc::render
