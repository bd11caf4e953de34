#include "render/thinning.h"

#include <algorithm>
#include <boost/geometry/algorithms/simplify.hpp>
#include <boost/geometry/geometries/register/linestring.hpp>
#include <boost/geometry/geometries/register/point.hpp>
#include <boost/geometry/strategies/strategies.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_set>

#include "render/render_error.h"

BOOST_GEOMETRY_REGISTER_POINT_2D(subfdc::render::Vec2, double, boost::geometry::cs::cartesian, x, y)
BOOST_GEOMETRY_REGISTER_LINESTRING(std::vector<subfdc::render::Vec2>)

namespace subfdc::render {
namespace {

// Below what 4x multisampling resolves (samples sit about half a pixel apart).
constexpr double kDrawingTolerancePx = 0.25;
constexpr double kFar = 1 << 30;

}  // namespace

std::vector<Vec2> ThinToPixelColumns(const std::vector<Vec2>& points) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  std::size_t first = 0;
  while (first < points.size()) {
    const double column = std::floor(points[first].x);
    std::size_t end = first + 1, lowest = first, highest = first;
    for (; end < points.size() && std::floor(points[end].x) == column; ++end) {
      if (points[end].y < points[lowest].y) lowest = end;
      if (points[end].y > points[highest].y) highest = end;
    }
    const std::size_t last = end - 1;
    // The four indices in increasing order, each once.
    std::size_t keep[4] = {first, std::min(lowest, highest), std::max(lowest, highest), last};
    for (int i = 0; i < 4; ++i) {
      if (i == 0 || keep[i] != keep[i - 1]) out.push_back(points[keep[i]]);
    }
    first = end;
  }
  return out;
}

std::vector<Vec2> SimplifyPolyline(const std::vector<Vec2>& points, double tolerance_px) {
  if (!std::isfinite(tolerance_px) || tolerance_px < 0.0) {
    throw RenderError("SimplifyPolyline tolerance_px = " + std::to_string(tolerance_px) +
                      ": must be finite and >= 0");
  }
  if (points.size() <= 2) return points;
  std::vector<Vec2> out;
  boost::geometry::simplify(points, out, tolerance_px);
  return out;
}

std::vector<Vec2> ThinForDrawing(const std::vector<Vec2>& points) {
  return SimplifyPolyline(ThinToPixelColumns(points), kDrawingTolerancePx);
}

std::vector<Vec2> OnePerPixel(const std::vector<Vec2>& points) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  std::unordered_set<std::uint64_t> occupied;
  for (const Vec2& p : points) {
    const double px = std::floor(p.x), py = std::floor(p.y);
    // Two 32-bit halves; positions beyond 2^30 px (far outside any image, clipped anyway) share
    // the key of the clamp, which only drops markers nobody sees.
    auto half = [](double v) {
      return static_cast<std::uint32_t>(static_cast<std::int32_t>(std::clamp(v, -kFar, kFar)));
    };
    const std::uint64_t key = (static_cast<std::uint64_t>(half(px)) << 32) | half(py);
    if (occupied.insert(key).second) out.push_back({px + 0.5, py + 0.5});
  }
  return out;
}

}  // namespace subfdc::render
