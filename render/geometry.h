#pragma once

#include <algorithm>

namespace subfdc::render {

/// A point in image pixels: x to the right, y down, (0, 0) the top-left corner of the image.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// An axis-aligned rectangle in image pixels (y down).
struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  bool Contains(Vec2 p) const { return p.x >= x && p.x <= right() && p.y >= y && p.y <= bottom(); }
  bool Intersects(const Rect& o) const {
    return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
  }
  bool Inside(const Rect& outer) const {
    return x >= outer.x && y >= outer.y && right() <= outer.right() && bottom() <= outer.bottom();
  }
  Rect Inset(double d) const {
    return {x + d, y + d, std::max(0.0, w - 2 * d), std::max(0.0, h - 2 * d)};
  }
};

/// Straight (not premultiplied) RGBA, each in [0, 1].
struct Color {
  float r = 0, g = 0, b = 0, a = 1;
};

constexpr Color Rgb(int r, int g, int b) {
  return {static_cast<float>(r) / 255.0f, static_cast<float>(g) / 255.0f,
          static_cast<float>(b) / 255.0f, 1.0f};
}

}  // namespace subfdc::render
