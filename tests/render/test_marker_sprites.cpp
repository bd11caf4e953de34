#include <gtest/gtest.h>

#include <vector>

#include "render/canvas.h"
#include "render/render_error.h"
#include "render/text.h"

namespace subfdc::render {
namespace {

std::vector<Vec2> Square(double h, bool clockwise_on_screen) {
  std::vector<Vec2> s = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  if (!clockwise_on_screen) std::swap(s[1], s[3]);
  return s;
}

int CoverageAt(const Font& f, const AtlasGlyph& g, int x, int y) {
  return f.atlas()
      .coverage[static_cast<std::size_t>(g.atlas_y + y) * f.atlas().size + g.atlas_x + x];
}

TEST(MarkerSprites, ShapeCoverageIsExactArea) {
  Font font;
  font.ResetAtlas(64);
  // Half-size 1.5 around a pixel centre: exactly the 3 x 3 pixels around it, fully covered.
  const AtlasGlyph& full = font.Shape("square 1.5", {Square(1.5, true)});
  EXPECT_EQ(full.width, 3);
  EXPECT_EQ(full.height, 3);
  EXPECT_EQ(full.bearing_x, -1);
  EXPECT_EQ(full.bearing_y, -1);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) EXPECT_EQ(CoverageAt(font, full, x, y), 255) << x << "," << y;
  }
  // Half-size 1: the centre pixel whole, its edge neighbours half, the corners a quarter.
  const AtlasGlyph& part = font.Shape("square 1", {Square(1.0, true)});
  ASSERT_EQ(part.width, 3);
  EXPECT_EQ(CoverageAt(font, part, 1, 1), 255);
  EXPECT_NEAR(CoverageAt(font, part, 0, 1), 128, 1);
  EXPECT_NEAR(CoverageAt(font, part, 1, 2), 128, 1);
  EXPECT_NEAR(CoverageAt(font, part, 2, 2), 64, 1);
  // The opposite orientation inside cuts a hole (non-zero winding): a one-pixel ring.
  const AtlasGlyph& ring = font.Shape("ring", {Square(2.5, true), Square(1.5, false)});
  ASSERT_EQ(ring.width, 5);
  ASSERT_EQ(ring.height, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 5; ++x) {
      const bool border = x == 0 || y == 0 || x == 4 || y == 4;
      EXPECT_EQ(CoverageAt(font, ring, x, y), border ? 255 : 0) << x << "," << y;
    }
  }
  // Same key, same placement: rasterized once per atlas.
  EXPECT_EQ(&font.Shape("ring", {}), &ring);
}

TEST(MarkerSprites, AtlasOverflowIsAnError) {
  Font font;
  font.ResetAtlas(8);
  EXPECT_THROW(font.Shape("big", {Square(6, true)}), RenderError);
}

TEST(MarkerSprites, AMarkerIsOneQuadAtItsPixelCentre) {
  Font font;
  font.ResetAtlas(256);
  Canvas sprites(font, true);
  sprites.Marker({100.2, 50.7}, MarkerShape::kCircle, 8, Rgb(0, 114, 178), false, 1.2);
  sprites.Marker({100.9, 50.1}, MarkerShape::kCircle, 8, Rgb(0, 114, 178), false, 1.2);
  ASSERT_EQ(sprites.vertices().size(), 12u);  // two quads
  for (std::size_t i = 0; i < 6; ++i) {       // the same pixel: the same quad
    EXPECT_EQ(sprites.vertices()[i].x, sprites.vertices()[i + 6].x);
    EXPECT_EQ(sprites.vertices()[i].y, sprites.vertices()[i + 6].y);
  }
  ASSERT_EQ(sprites.batches().size(), 1u);
  EXPECT_TRUE(sprites.batches()[0].textured);
  // Centred: an 8 px circle around the centre of pixel (100, 50) spans 96.5 to 104.5.
  float x_lo = 1e9f, x_hi = -1e9f;
  for (const Vertex& v : sprites.vertices()) x_lo = std::min(x_lo, v.x), x_hi = std::max(x_hi, v.x);
  EXPECT_EQ(x_lo, 96.0f);
  EXPECT_EQ(x_hi, 105.0f);
  // Without sprites the same circle is an outline of 14 quads.
  Canvas triangles(font, false);
  triangles.Marker({100.2, 50.7}, MarkerShape::kCircle, 8, Rgb(0, 114, 178), false, 1.2);
  EXPECT_EQ(triangles.vertices().size(), 14u * 6u);
  EXPECT_FALSE(triangles.batches()[0].textured);
}

}  // namespace
}  // namespace subfdc::render
