#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/geometry.h"
#include "render/text.h"

namespace subfdc::render {

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

/// A label placed at an anchor. Alignment is along and across the reading direction; `vertical`
/// text reads bottom to top (a y-axis label), so its HAlign runs up the image.
struct TextItem {
  std::string text;  // marked-up UTF-8, see ParseMarkup
  Vec2 anchor;
  HAlign h_align = HAlign::kLeft;
  VAlign v_align = VAlign::kBaseline;
  double size_px = 12.0;
  Color color{0, 0, 0, 1};
  bool vertical = false;
};

/// The box a TextItem occupies (its line box: advance width by ascent + descent), exactly where
/// Canvas::Text draws it. Layouts use it to keep labels apart and inside the image.
Rect TextBounds(const Font& font, const TextItem& item);

enum class MarkerShape { kCircle, kSquare, kTriangle, kDiamond, kCross, kPlus };

/// Dash pattern in pixels; on_px == 0 means a solid line.
struct Dash {
  double on_px = 0.0;
  double off_px = 0.0;
};

/// One triangle vertex as the GL painter consumes it: position in image pixels, atlas texel
/// coordinates (textured batches only) and colour.
struct Vertex {
  float x, y, u, v, r, g, b, a;
};

/// A run of triangles drawn with one state: textured (glyphs) or flat, clipped to a scissor
/// rectangle or not.
struct Batch {
  bool textured = false;
  std::optional<Rect> clip;
  std::size_t first = 0;
  std::size_t count = 0;
};

/// Collects a figure as triangles on the CPU (lines become quads with round joins, markers fans,
/// text glyph quads) so that drawing is one pass of the GL painter and the geometry itself is
/// testable without GL. Coordinates are image pixels, y down.
class Canvas {
 public:
  /// `marker_sprites`: markers become one textured quad each, their shape rasterized once per
  /// figure into the font's atlas (Font::Shape) and placed with its centre at the centre of the
  /// pixel that holds the requested centre; otherwise each marker is triangles where it falls.
  /// A sprite costs two triangles where a circle costs 14 to 28, which is what llvmpipe's time
  /// follows in a figure of thousands of markers.
  explicit Canvas(Font& font, bool marker_sprites = false)
      : font_(font), marker_sprites_(marker_sprites) {}

  /// Clips everything drawn afterwards to `clip` (whole pixels), or nothing with std::nullopt.
  void SetClip(std::optional<Rect> clip) { clip_ = clip; }

  void FillRect(const Rect& r, Color c);
  /// Fills a convex polygon given in order.
  void FillConvex(const std::vector<Vec2>& polygon, Color c);
  /// Draws a polyline of `width_px` with round joins; points closer than half a pixel to the last
  /// drawn one are skipped, which keeps dense series cheap without changing their look.
  void Polyline(const std::vector<Vec2>& points, double width_px, Color c, Dash dash = {});
  void Line(Vec2 a, Vec2 b, double width_px, Color c, Dash dash = {});
  /// A marker of outer size `size_px` centred at `p`; open shapes are outlined with `line_px`.
  void Marker(Vec2 p, MarkerShape shape, double size_px, Color c, bool filled, double line_px);
  void Text(const TextItem& item);

  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Batch>& batches() const { return batches_; }
  Font& font() { return font_; }

 private:
  void Triangle(Vec2 a, Vec2 b, Vec2 c, Color color);
  void Quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Color color);
  void Disc(Vec2 center, double radius, Color color, int segments);
  void Segment(Vec2 a, Vec2 b, double width, Color color);
  void SolidPolyline(const std::vector<Vec2>& points, double width, Color c);
  void BeginBatch(bool textured);
  void MarkerSprite(Vec2 p, MarkerShape shape, double size_px, Color c, bool filled,
                    double line_px);
  void TexturedQuad(Vec2 top_left, const AtlasGlyph& g, Color k);

  Font& font_;
  bool marker_sprites_ = false;
  std::optional<Rect> clip_;
  std::vector<Vertex> vertices_;
  std::vector<Batch> batches_;
};

}  // namespace subfdc::render
