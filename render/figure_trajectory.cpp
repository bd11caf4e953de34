#include <algorithm>
#include <array>
#include <cmath>

#include "render/figures.h"
#include "render/render_error.h"
#include "render/thinning.h"

namespace subfdc::render {
namespace {

constexpr double kVerticalAspect = 0.8;  // box height relative to its horizontal sides
constexpr double kDegToRad = 1.0 / kDegreesPerRadian;

// A point of the normalized box, each coordinate in [-1, 1] (z scaled by kVerticalAspect).
struct Unit3 {
  double x, y, z;
};

double Normalize(const AxisTicks& a, double v) {
  return 2.0 * (v - a.lo) / (a.hi - a.lo) - 1.0;
}

// MATLAB's view(az, el): screen right, screen up and the direction towards the viewer.
struct View {
  Unit3 right, up, toward;
  explicit View(double az_deg, double el_deg) {
    const double az = az_deg * kDegToRad, el = el_deg * kDegToRad;
    right = {std::cos(az), std::sin(az), 0.0};
    up = {-std::sin(el) * std::sin(az), std::sin(el) * std::cos(az), std::cos(el)};
    toward = {std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)};
  }
  Vec2 Project(const Unit3& p) const {
    return {right.x * p.x + right.y * p.y + right.z * p.z, up.x * p.x + up.y * p.y + up.z * p.z};
  }
};

Unit3 ToUnit(const TrajectoryLayout& l, double e, double n, double u) {
  return {Normalize(l.east_ft, e), Normalize(l.north_ft, n),
          Normalize(l.up_ft, u) * kVerticalAspect};
}

// The far face of each axis: -1 or +1 (the side away from the viewer).
std::array<double, 3> FarSides(const View& v) {
  return {v.toward.x > 0 ? -1.0 : 1.0, v.toward.y > 0 ? -1.0 : 1.0, v.toward.z > 0 ? -1.0 : 1.0};
}

Vec2 UnitToPixel(const TrajectoryLayout& l, const Unit3& p) {
  const Vec2 s = View(l.azimuth_deg, l.elevation_deg).Project(p);
  return {l.center.x + l.scale * s.x, l.center.y - l.scale * s.y};
}

}  // namespace

Vec2 TrajectoryLayout::BoxToPixel(double e, double n, double u) const {
  return UnitToPixel(*this, ToUnit(*this, e, n, u));
}

Vec2 TrajectoryLayout::ToPixel(const Point3& p) const {
  return BoxToPixel(p.y_m * kFeetPerMetre, p.x_m * kFeetPerMetre, -p.depth_m * kFeetPerMetre);
}

TrajectoryLayout LayoutTrajectory(const Font& font, const TrajectoryFigureData& d,
                                  const RenderOptions& options) {
  const double s = options.pixel_density;
  const Typography type = ScaledTypography(s);
  const double W = options.width_px, H = options.height_px, pad = type.pad_px;
  TrajectoryLayout l;
  l.frame.width_px = options.width_px;
  l.frame.height_px = options.height_px;
  l.frame.density = s;
  l.frame.thin = options.thin_to_pixels;
  l.azimuth_deg = d.azimuth_deg;
  l.elevation_deg = d.elevation_deg;

  double e0 = INFINITY, e1 = -INFINITY, n0 = INFINITY, n1 = -INFINITY, u0 = INFINITY,
         u1 = -INFINITY;
  auto extend = [&](const Point3& p) {
    const double e = p.y_m * kFeetPerMetre, n = p.x_m * kFeetPerMetre,
                 u = -p.depth_m * kFeetPerMetre;
    e0 = std::min(e0, e), e1 = std::max(e1, e);
    n0 = std::min(n0, n), n1 = std::max(n1, n);
    u0 = std::min(u0, u), u1 = std::max(u1, u);
  };
  for (const Point3& p : d.basis) extend(p);
  for (const Point3& p : d.real) extend(p);
  if (d.fault_point) extend(*d.fault_point);
  if (d.detection_point) extend(*d.detection_point);
  if (d.switch_point) extend(*d.switch_point);
  l.east_ft = NiceAxis(e0, e1, 5, 0.0, true);
  l.north_ft = NiceAxis(n0, n1, 5, 0.0, true);
  l.up_ft = NiceAxis(u0, u1, 4, 0.0, true);

  double top = PlaceFigureTitle(font, type, d.title, W, pad * 1.5, l.frame);
  std::vector<LegendEntry> legend = {
      {"basis", palette::kBasis, true, 4.0, {}, std::nullopt, false}};
  if (!d.real.empty())
    legend.push_back({"real", palette::kReal, true, 2.0, {}, std::nullopt, false});
  if (d.fault_point)
    legend.push_back({"fault", palette::kFault, false, 0, {}, MarkerShape::kCross, false});
  if (d.detection_point) {
    legend.push_back({"detection", palette::kDetection, false, 0, {}, MarkerShape::kCircle, true});
  }
  if (d.switch_point) {
    legend.push_back(
        {"controller switch", palette::kSwitch, false, 0, {}, MarkerShape::kDiamond, true});
  }
  top += LayoutLegend(font, type, s, legend, 2 * pad, top, W - 4 * pad, l.frame) + pad;

  // Fit the projected box into what is left, keeping room for tick and axis labels around it.
  const double label_room = 95 * s;
  l.plot_area =
      Rect{label_room, top + label_room * 0.6, W - 2 * label_room, H - top - label_room * 1.6};
  if (l.plot_area.w < 100 * s || l.plot_area.h < 100 * s) {
    throw RenderError("the image of " + std::to_string(options.width_px) + "x" +
                      std::to_string(options.height_px) +
                      " px is too small for the 3-D trajectory");
  }
  const View view(d.azimuth_deg, d.elevation_deg);
  double sx0 = INFINITY, sx1 = -INFINITY, sy0 = INFINITY, sy1 = -INFINITY;
  for (double x : {-1.0, 1.0}) {
    for (double y : {-1.0, 1.0}) {
      for (double z : {-kVerticalAspect, kVerticalAspect}) {
        const Vec2 p = view.Project({x, y, z});
        sx0 = std::min(sx0, p.x), sx1 = std::max(sx1, p.x);
        sy0 = std::min(sy0, p.y), sy1 = std::max(sy1, p.y);
      }
    }
  }
  l.scale = std::min(l.plot_area.w / (sx1 - sx0), l.plot_area.h / (sy1 - sy0));
  l.center = {l.plot_area.x + l.plot_area.w / 2 - l.scale * (sx0 + sx1) / 2,
              l.plot_area.y + l.plot_area.h / 2 + l.scale * (sy0 + sy1) / 2};

  // Tick labels along three edges of the box: east and north on the bottom edges nearest the
  // viewer, depth on the vertical edge furthest left on screen.
  const auto far = FarSides(view);
  const Unit3 centre{0, 0, 0};
  const double gap = 6 * s;
  const Vec2 c_px = UnitToPixel(l, centre);
  auto place_along = [&](Unit3 edge_point, Unit3 outward, const std::string& text, double size,
                         TextRole role, double extra) {
    const Vec2 at = UnitToPixel(l, edge_point);
    const Vec2 out_px = UnitToPixel(
        l, {edge_point.x + outward.x, edge_point.y + outward.y, edge_point.z + outward.z});
    double dx = out_px.x - at.x, dy = out_px.y - at.y;
    const double len = std::hypot(dx, dy);
    if (len < 1e-9) {
      dx = at.x - c_px.x, dy = at.y - c_px.y;
    }
    const double norm = std::max(1e-9, std::hypot(dx, dy));
    dx /= norm, dy /= norm;
    const TextExtent e = font.Measure(text, size);
    const double reach = std::abs(dx) * e.width / 2 + std::abs(dy) * e.height() / 2;
    const double dist = gap + extra + reach;
    TextItem item{text,
                  {at.x + dx * dist, at.y + dy * dist},
                  HAlign::kCenter,
                  VAlign::kMiddle,
                  size,
                  palette::kText,
                  false};
    l.frame.texts.push_back(PlaceText(font, item, role));
    return reach * 2;  // the label's depth in the outward direction
  };
  const double near_y = -far[1], near_x = -far[0], bottom = far[2] * kVerticalAspect;
  const double z_bottom = far[2];
  // Vertical edge: the corner furthest left on screen.
  double best_x = INFINITY, corner_x = 1, corner_y = 1;
  for (double x : {-1.0, 1.0}) {
    for (double y : {-1.0, 1.0}) {
      const double px = UnitToPixel(l, {x, y, 0}).x;
      if (px < best_x - 1e-9) best_x = px, corner_x = x, corner_y = y;
    }
  }
  double east_depth = 0, north_depth = 0, up_depth = 0;
  std::vector<PlacedText> axis_titles;
  for (double t : l.east_ft.ticks) {
    const Unit3 p{Normalize(l.east_ft, t), near_y, bottom};
    east_depth =
        std::max(east_depth, place_along(p, {0, near_y, z_bottom}, FormatTick(t, l.east_ft.step),
                                         type.tick_px, TextRole::kTickLabel, 0));
  }
  for (double t : l.north_ft.ticks) {
    const Unit3 p{near_x, Normalize(l.north_ft, t), bottom};
    north_depth =
        std::max(north_depth, place_along(p, {near_x, 0, z_bottom}, FormatTick(t, l.north_ft.step),
                                          type.tick_px, TextRole::kTickLabel, 0));
  }
  for (double t : l.up_ft.ticks) {
    const Unit3 p{corner_x, corner_y, Normalize(l.up_ft, t) * kVerticalAspect};
    up_depth =
        std::max(up_depth, place_along(p, {corner_x, corner_y, 0}, FormatTick(-t, l.up_ft.step),
                                       type.tick_px, TextRole::kTickLabel, 0));
  }
  // Axis titles at the middle of each labelled edge, beyond its tick labels. They go first in
  // the label list so the overlap pass keeps them and drops colliding tick labels instead.
  const std::size_t first_title = l.frame.texts.size();
  place_along({0, near_y, bottom}, {0, near_y, z_bottom}, "east (ft)", type.label_px,
              TextRole::kAxisLabel, east_depth + gap);
  place_along({near_x, 0, bottom}, {near_x, 0, z_bottom}, "north (ft)", type.label_px,
              TextRole::kAxisLabel, north_depth + gap);
  place_along({corner_x, corner_y, 0}, {corner_x, corner_y, 0}, "depth (ft)", type.label_px,
              TextRole::kAxisLabel, up_depth + gap);
  std::rotate(l.frame.texts.begin() + static_cast<std::ptrdiff_t>(first_title) -
                  static_cast<std::ptrdiff_t>(l.east_ft.ticks.size() + l.north_ft.ticks.size() +
                                              l.up_ft.ticks.size()),
              l.frame.texts.begin() + static_cast<std::ptrdiff_t>(first_title),
              l.frame.texts.end());
  KeepLabelsApart(l.frame);
  return l;
}

void DrawTrajectory(Canvas& canvas, const TrajectoryLayout& l, const TrajectoryFigureData& d) {
  const double s = l.frame.density;
  const View view(l.azimuth_deg, l.elevation_deg);
  const auto far = FarSides(view);
  const double zf = far[2] * kVerticalAspect, za = kVerticalAspect;
  auto px = [&](double x, double y, double z) { return UnitToPixel(l, {x, y, z}); };
  const double thin = std::max(1.0, std::round(s));
  // Grid on the three far faces.
  for (double t : l.east_ft.ticks) {
    const double x = Normalize(l.east_ft, t);
    canvas.Line(px(x, far[1], -za), px(x, far[1], za), thin, palette::kGrid);  // north face
    canvas.Line(px(x, -1, zf), px(x, 1, zf), thin, palette::kGrid);            // floor
  }
  for (double t : l.north_ft.ticks) {
    const double y = Normalize(l.north_ft, t);
    canvas.Line(px(far[0], y, -za), px(far[0], y, za), thin, palette::kGrid);
    canvas.Line(px(-1, y, zf), px(1, y, zf), thin, palette::kGrid);
  }
  for (double t : l.up_ft.ticks) {
    const double z = Normalize(l.up_ft, t) * kVerticalAspect;
    canvas.Line(px(far[0], -1, z), px(far[0], 1, z), thin, palette::kGrid);
    canvas.Line(px(-1, far[1], z), px(1, far[1], z), thin, palette::kGrid);
  }
  // Outlines of the far faces, and the three labelled edges with tick marks.
  const double nx = -far[0], ny = -far[1];
  for (const auto& [a, b] :
       std::initializer_list<std::pair<Unit3, Unit3>>{{{far[0], -1, zf}, {far[0], 1, zf}},
                                                      {{-1, far[1], zf}, {1, far[1], zf}},
                                                      {{far[0], far[1], -za}, {far[0], far[1], za}},
                                                      {{far[0], -1, -zf}, {far[0], 1, -zf}},
                                                      {{-1, far[1], -zf}, {1, far[1], -zf}},
                                                      {{far[0], ny, -za}, {far[0], ny, za}},
                                                      {{nx, far[1], -za}, {nx, far[1], za}},
                                                      {{-1, ny, zf}, {1, ny, zf}},
                                                      {{nx, -1, zf}, {nx, 1, zf}}}) {
    canvas.Line(UnitToPixel(l, a), UnitToPixel(l, b), thin, palette::kFrame);
  }
  // Paths: the basis wider underneath, so both show where they coincide before the fault.
  for (const auto& [path, color, width] :
       {std::tuple{&d.basis, palette::kBasis, 5.0}, std::tuple{&d.real, palette::kReal, 2.0}}) {
    std::vector<Vec2> points;
    points.reserve(path->size());
    for (const Point3& p : *path) points.push_back(l.ToPixel(p));
    canvas.Polyline(l.frame.thin ? ThinForDrawing(points) : points, width * s, color);
  }
  if (d.fault_point) {
    canvas.Marker(l.ToPixel(*d.fault_point), MarkerShape::kCross, 14 * s, palette::kFault, false,
                  2.5 * s);
  }
  if (d.detection_point) {
    canvas.Marker(l.ToPixel(*d.detection_point), MarkerShape::kCircle, 11 * s, palette::kDetection,
                  true, 0);
  }
  if (d.switch_point) {
    canvas.Marker(l.ToPixel(*d.switch_point), MarkerShape::kDiamond, 12 * s, palette::kSwitch, true,
                  0);
  }
}

}  // namespace subfdc::render
