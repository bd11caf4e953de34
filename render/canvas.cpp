#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace subfdc::render {
namespace {

struct PenFrame {
  Vec2 origin;  // pen origin on the baseline, whole pixels
  Vec2 right;   // reading direction
  Vec2 down;    // from the baseline towards the descenders
};

PenFrame PenFor(const Font& font, const TextItem& item, TextExtent* extent_out) {
  const TextExtent e = font.Measure(item.text, item.size_px);
  if (extent_out != nullptr) *extent_out = e;
  double along = 0.0;  // offset of the pen origin from the anchor along the text
  switch (item.h_align) {
    case HAlign::kLeft:
      along = 0.0;
      break;
    case HAlign::kCenter:
      along = -e.width / 2;
      break;
    case HAlign::kRight:
      along = -e.width;
      break;
  }
  double across = 0.0;  // offset of the baseline from the anchor, positive down the glyphs
  switch (item.v_align) {
    case VAlign::kTop:
      across = e.ascent;
      break;
    case VAlign::kMiddle:
      across = (e.ascent - e.descent) / 2;
      break;
    case VAlign::kBaseline:
      across = 0.0;
      break;
    case VAlign::kBottom:
      across = -e.descent;
      break;
  }
  PenFrame f;
  f.right = item.vertical ? Vec2{0, -1} : Vec2{1, 0};
  f.down = item.vertical ? Vec2{1, 0} : Vec2{0, 1};
  f.origin = {std::round(item.anchor.x + along * f.right.x + across * f.down.x),
              std::round(item.anchor.y + along * f.right.y + across * f.down.y)};
  return f;
}

Vec2 Map(const PenFrame& f, double along, double across) {
  return {f.origin.x + along * f.right.x + across * f.down.x,
          f.origin.y + along * f.right.y + across * f.down.y};
}

}  // namespace

Rect TextBounds(const Font& font, const TextItem& item) {
  TextExtent e;
  const PenFrame f = PenFor(font, item, &e);
  const Vec2 a = Map(f, 0, -e.ascent);
  const Vec2 b = Map(f, e.width, e.descent);
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::abs(b.x - a.x), std::abs(b.y - a.y)};
}

void Canvas::BeginBatch(bool textured) {
  const bool same_clip =
      !batches_.empty() && batches_.back().clip.has_value() == clip_.has_value() &&
      (!clip_ || (batches_.back().clip->x == clip_->x && batches_.back().clip->y == clip_->y &&
                  batches_.back().clip->w == clip_->w && batches_.back().clip->h == clip_->h));
  if (!batches_.empty() && batches_.back().textured == textured && same_clip) return;
  batches_.push_back({textured, clip_, vertices_.size(), 0});
}

void Canvas::Triangle(Vec2 a, Vec2 b, Vec2 c, Color k) {
  BeginBatch(false);
  for (const Vec2& p : {a, b, c}) {
    vertices_.push_back(
        {static_cast<float>(p.x), static_cast<float>(p.y), 0, 0, k.r, k.g, k.b, k.a});
  }
  batches_.back().count += 3;
}

void Canvas::Quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Color k) {
  Triangle(a, b, c, k);
  Triangle(a, c, d, k);
}

void Canvas::FillRect(const Rect& r, Color c) {
  Quad({r.x, r.y}, {r.right(), r.y}, {r.right(), r.bottom()}, {r.x, r.bottom()}, c);
}

void Canvas::FillConvex(const std::vector<Vec2>& polygon, Color c) {
  for (std::size_t i = 2; i < polygon.size(); ++i)
    Triangle(polygon[0], polygon[i - 1], polygon[i], c);
}

void Canvas::Disc(Vec2 center, double radius, Color color, int segments) {
  Vec2 prev{center.x + radius, center.y};
  for (int i = 1; i <= segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    const Vec2 next{center.x + radius * std::cos(a), center.y + radius * std::sin(a)};
    Triangle(center, prev, next, color);
    prev = next;
  }
}

void Canvas::Segment(Vec2 a, Vec2 b, double width, Color color) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  if (len == 0.0) return;
  const double nx = -dy / len * width / 2, ny = dx / len * width / 2;
  Quad({a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny},
       color);
}

void Canvas::SolidPolyline(const std::vector<Vec2>& points, double width, Color c) {
  if (points.size() < 2) return;
  // Joins matter only for lines wide enough to show a notch at a bend.
  const bool joins = width >= 1.8;
  const int join_segments = width < 4 ? 8 : 12;
  // A bend of less than ~10 degrees leaves a notch under a tenth of the width: no join needed,
  // which keeps smooth dense curves at one quad per segment.
  constexpr double kMinJoinCos = 0.985;
  Vec2 last = points.front();
  Vec2 pending{};  // the drawn vertex whose join waits for the next direction
  bool has_pending = false;
  Vec2 last_dir{};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2& p = points[i];
    const bool final_point = i + 1 == points.size();
    const double len = std::hypot(p.x - last.x, p.y - last.y);
    if ((!final_point && len < 0.5) || len == 0.0) continue;
    const Vec2 dir{(p.x - last.x) / len, (p.y - last.y) / len};
    if (joins && has_pending && dir.x * last_dir.x + dir.y * last_dir.y < kMinJoinCos) {
      Disc(pending, width / 2, c, join_segments);
    }
    Segment(last, p, width, c);
    pending = p;
    has_pending = true;
    last_dir = dir;
    last = p;
  }
}

void Canvas::Polyline(const std::vector<Vec2>& points, double width_px, Color c, Dash dash) {
  if (dash.on_px <= 0.0) {
    SolidPolyline(points, width_px, c);
    return;
  }
  // Walks the path with a running phase so the dashes continue across vertices.
  const double period = dash.on_px + dash.off_px;
  double phase = 0.0;
  std::vector<Vec2> piece;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2 a = points[i - 1], b = points[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double s = 0.0;
    while (s < len) {
      const bool on = phase < dash.on_px;
      const double left_in_state = on ? dash.on_px - phase : period - phase;
      const double step = std::min(left_in_state, len - s);
      const Vec2 p0{a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len};
      const Vec2 p1{a.x + (b.x - a.x) * (s + step) / len, a.y + (b.y - a.y) * (s + step) / len};
      if (on) {
        if (piece.empty()) piece.push_back(p0);
        piece.push_back(p1);
      } else if (!piece.empty()) {
        SolidPolyline(piece, width_px, c);
        piece.clear();
      }
      s += step;
      phase += step;
      if (phase >= period) phase -= period;
    }
  }
  if (piece.size() >= 2) SolidPolyline(piece, width_px, c);
}

void Canvas::Line(Vec2 a, Vec2 b, double width_px, Color c, Dash dash) {
  Polyline({a, b}, width_px, c, dash);
}

namespace {

// Twice the signed area: positive for one orientation, negative for the other.
double SignedArea2(const std::vector<Vec2>& polygon) {
  double a = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& p = polygon[i];
    const Vec2& q = polygon[(i + 1) % polygon.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a;
}

// `polygon` in the orientation of positive area (`positive`) or the other.
std::vector<Vec2> Oriented(std::vector<Vec2> polygon, bool positive) {
  if ((SignedArea2(polygon) > 0) != positive) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

std::vector<Vec2> RegularPolygon(double radius, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    p.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return p;
}

// The rectangle of a segment from a to b, `width` wide.
std::vector<Vec2> SegmentOutline(Vec2 a, Vec2 b, double width) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double nx = -(b.y - a.y) / len * width / 2, ny = (b.x - a.x) / len * width / 2;
  return Oriented(
      {{a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}},
      true);
}

// The outline of a marker around (0, 0) for Font::Shape, with the triangle drawing's geometry:
// the same corners, line widths and round corners of open shapes, circles as 48-gons (their
// coverage is exact, so more sides cost nothing per figure).
std::vector<std::vector<Vec2>> MarkerContours(MarkerShape shape, double size_px, bool filled,
                                              double line_px) {
  const double r = size_px / 2;
  std::vector<Vec2> outline;
  switch (shape) {
    case MarkerShape::kCircle:
      if (filled) return {RegularPolygon(r, 48)};
      return {Oriented(RegularPolygon(r, 48), true),
              Oriented(RegularPolygon(std::max(0.0, r - line_px), 48), false)};
    case MarkerShape::kSquare: {
      const double h = r * 0.85;
      outline = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
      break;
    }
    case MarkerShape::kTriangle:
      outline = {{0, -r}, {r * 0.866, r * 0.5}, {-r * 0.866, r * 0.5}};
      break;
    case MarkerShape::kDiamond:
      outline = {{0, -r}, {r * 0.8, 0}, {0, r}, {-r * 0.8, 0}};
      break;
    case MarkerShape::kCross: {
      const double h = r * 0.75;
      return {SegmentOutline({-h, -h}, {h, h}, line_px), SegmentOutline({-h, h}, {h, -h}, line_px)};
    }
    case MarkerShape::kPlus:
      return {SegmentOutline({-r, 0}, {r, 0}, line_px), SegmentOutline({0, -r}, {0, r}, line_px)};
  }
  if (filled) return {outline};
  std::vector<std::vector<Vec2>> contours;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec2 a = outline[i], b = outline[(i + 1) % outline.size()];
    contours.push_back(SegmentOutline(a, b, line_px));
    std::vector<Vec2> corner = RegularPolygon(line_px / 2, 16);
    for (Vec2& v : corner) v = {v.x + b.x, v.y + b.y};
    contours.push_back(Oriented(corner, true));
  }
  return contours;
}

}  // namespace

void Canvas::TexturedQuad(Vec2 top_left, const AtlasGlyph& g, Color k) {
  if (g.width <= 0 || g.height <= 0) return;
  BeginBatch(true);
  const float x0 = static_cast<float>(top_left.x), y0 = static_cast<float>(top_left.y);
  const float x1 = x0 + static_cast<float>(g.width), y1 = y0 + static_cast<float>(g.height);
  const float u0 = static_cast<float>(g.atlas_x), v0 = static_cast<float>(g.atlas_y);
  const float u1 = u0 + static_cast<float>(g.width), v1 = v0 + static_cast<float>(g.height);
  const float corners[4][4] = {
      {x0, y0, u0, v0}, {x1, y0, u1, v0}, {x1, y1, u1, v1}, {x0, y1, u0, v1}};
  for (int idx : {0, 1, 2, 0, 2, 3}) {
    const float* c = corners[idx];
    vertices_.push_back({c[0], c[1], c[2], c[3], k.r, k.g, k.b, k.a});
  }
  batches_.back().count += 6;
}

void Canvas::MarkerSprite(Vec2 p, MarkerShape shape, double size_px, Color c, bool filled,
                          double line_px) {
  char key[96];
  std::snprintf(key, sizeof key, "marker %d %d %.4f %.4f", static_cast<int>(shape), filled ? 1 : 0,
                size_px, filled ? 0.0 : line_px);
  const AtlasGlyph& g = font_.Shape(key, MarkerContours(shape, size_px, filled, line_px));
  TexturedQuad({std::floor(p.x) + g.bearing_x, std::floor(p.y) + g.bearing_y}, g, c);
}

void Canvas::Marker(Vec2 p, MarkerShape shape, double size_px, Color c, bool filled,
                    double line_px) {
  if (marker_sprites_) {
    MarkerSprite(p, shape, size_px, c, filled, line_px);
    return;
  }
  const double r = size_px / 2;
  std::vector<Vec2> outline;
  switch (shape) {
    case MarkerShape::kCircle: {
      if (filled) {
        Disc(p, r, c, size_px < 12 ? 14 : 24);
        return;
      }
      const int n = size_px < 12 ? 14 : 24;
      for (int i = 0; i <= n; ++i) {
        const double a = 2 * std::numbers::pi * i / n;
        outline.push_back(
            {p.x + (r - line_px / 2) * std::cos(a), p.y + (r - line_px / 2) * std::sin(a)});
      }
      break;
    }
    case MarkerShape::kSquare: {
      const double h = r * 0.85;
      outline = {{p.x - h, p.y - h}, {p.x + h, p.y - h}, {p.x + h, p.y + h}, {p.x - h, p.y + h}};
      break;
    }
    case MarkerShape::kTriangle:
      outline = {
          {p.x, p.y - r}, {p.x + r * 0.866, p.y + r * 0.5}, {p.x - r * 0.866, p.y + r * 0.5}};
      break;
    case MarkerShape::kDiamond:
      outline = {{p.x, p.y - r}, {p.x + r * 0.8, p.y}, {p.x, p.y + r}, {p.x - r * 0.8, p.y}};
      break;
    case MarkerShape::kCross: {
      const double h = r * 0.75;
      Segment({p.x - h, p.y - h}, {p.x + h, p.y + h}, line_px, c);
      Segment({p.x - h, p.y + h}, {p.x + h, p.y - h}, line_px, c);
      return;
    }
    case MarkerShape::kPlus:
      Segment({p.x - r, p.y}, {p.x + r, p.y}, line_px, c);
      Segment({p.x, p.y - r}, {p.x, p.y + r}, line_px, c);
      return;
  }
  if (filled) {
    FillConvex(outline, c);
    return;
  }
  if (shape != MarkerShape::kCircle) outline.push_back(outline.front());
  // Closed outline: draw every segment with a join at every corner.
  for (std::size_t i = 1; i < outline.size(); ++i) {
    Segment(outline[i - 1], outline[i], line_px, c);
    if (shape != MarkerShape::kCircle) Disc(outline[i], line_px / 2, c, 8);
  }
}

void Canvas::Text(const TextItem& item) {
  const PenFrame f = PenFor(font_, item, nullptr);
  BeginBatch(true);
  const Color k = item.color;
  double pen = 0.0;
  for (const TextRun& run : ParseMarkup(item.text)) {
    const int px = RunPixelSize(run, item.size_px);
    const double shift = std::round(run.baseline_shift * item.size_px);
    for (char32_t cp : run.text) {
      const AtlasGlyph& g = font_.Glyph(cp, px);
      if (g.width > 0 && g.height > 0) {
        const double l = pen + g.bearing_x, t = shift - g.bearing_y;
        const Vec2 corners[4] = {Map(f, l, t), Map(f, l + g.width, t),
                                 Map(f, l + g.width, t + g.height), Map(f, l, t + g.height)};
        const float u0 = static_cast<float>(g.atlas_x), v0 = static_cast<float>(g.atlas_y);
        const float u1 = u0 + static_cast<float>(g.width), v1 = v0 + static_cast<float>(g.height);
        const float uv[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
        for (int idx : {0, 1, 2, 0, 2, 3}) {
          vertices_.push_back({static_cast<float>(corners[idx].x),
                               static_cast<float>(corners[idx].y), uv[idx][0], uv[idx][1], k.r, k.g,
                               k.b, k.a});
        }
        batches_.back().count += 6;
      }
      pen += g.advance;
    }
  }
}

}  // namespace subfdc::render
