#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "render/geometry.h"

namespace subfdc::render {

/// The font every figure uses: DejaVu Sans from Debian's fonts-dejavu-core.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// A piece of text at one size and baseline offset. Labels use a small markup for the paper's
/// notation: "_{...}" is a subscript and "^{...}" a superscript (T²_{sum}, n_{obsv}); everything
/// else is UTF-8 (T², °, α, −).
struct TextRun {
  std::u32string text;
  double scale = 1.0;           // of the nominal size
  double baseline_shift = 0.0;  // in units of the nominal size, positive down
};

/// Splits marked-up UTF-8 into runs. Invalid UTF-8 becomes U+FFFD; an unclosed "{" runs to the end.
std::vector<TextRun> ParseMarkup(const std::string& utf8);

/// The extent of a line of text relative to its pen origin on the baseline (pixels, y down):
/// it spans x in [0, width] and y in [-ascent, descent]. ascent/descent are the font's line box,
/// not the ink, so labels of one size line up whatever their letters.
struct TextExtent {
  double width = 0.0;
  double ascent = 0.0;
  double descent = 0.0;
  double height() const { return ascent + descent; }
};

/// A glyph bitmap placed in the atlas.
struct AtlasGlyph {
  int atlas_x = 0, atlas_y = 0;  // top-left texel in the atlas
  int width = 0, height = 0;     // bitmap size in pixels
  int bearing_x = 0;             // pen to the bitmap's left edge
  int bearing_y = 0;             // baseline up to the bitmap's top edge
  int advance = 0;               // pen advance, whole pixels
};

/// A single-channel coverage texture holding every glyph drawn in one frame (shelf packing).
struct GlyphAtlas {
  int size = 0;
  std::vector<std::uint8_t> coverage;  // size * size, row 0 at the top
};

/// FreeType face of one TrueType file; measures text and rasterizes glyphs into an atlas.
/// Not thread-safe (FreeType faces are not): each Renderer owns its own Font.
class Font {
 public:
  /// Loads the face; throws RenderError naming the path if FreeType cannot open it.
  explicit Font(const std::string& path = kDefaultFontPath);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  /// Extent of marked-up text at a nominal size in pixels (whole-pixel advances, as drawn).
  TextExtent Measure(const std::string& utf8, double size_px) const;

  /// Starts a new atlas: glyph positions then depend on the current frame only, so the bytes of a
  /// figure do not depend on what was rendered before it.
  void ResetAtlas(int atlas_size);
  /// The glyph for `codepoint` at `size_px` whole pixels, rasterized into the atlas on first use.
  /// Throws RenderError if the atlas is full.
  const AtlasGlyph& Glyph(char32_t codepoint, int size_px);
  /// A filled shape rasterized with FreeType's anti-aliased outline renderer (exact area
  /// coverage) into the atlas on first use under `key`. `contours` are closed polygons in pixels
  /// around the shape's centre, y down; they are filled with the non-zero winding rule, so
  /// contours of one orientation unite and one of the opposite orientation inside them cuts a
  /// hole. The centre sits at the centre of a pixel: the bitmap's top-left corner is bearing_x
  /// pixels right of and bearing_y pixels below that pixel's top-left corner (advance 0). The
  /// key must name the contours: equal keys are assumed to be equal shapes within one atlas.
  /// Throws RenderError if the atlas is full or FreeType fails.
  const AtlasGlyph& Shape(const std::string& key, const std::vector<std::vector<Vec2>>& contours);
  const GlyphAtlas& atlas() const { return atlas_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GlyphAtlas atlas_;
  /// Copies a `width` x `height` coverage bitmap (rows `pitch` bytes apart) into the next free
  /// place of the atlas; returns its top-left texel. Throws RenderError if the atlas is full.
  std::pair<int, int> Place(const unsigned char* rows, int pitch, int width, int height);

  // What FreeType computed for a glyph, kept for the Font's life: the same (codepoint, size)
  // always gives the same metrics and bitmap, so keeping them changes no byte of a figure, and
  // hinting and rasterizing (most of the CPU time of a figure's text) happen once per Font.
  struct RasterizedGlyph {
    AtlasGlyph metrics;                // atlas_x, atlas_y unused
    std::vector<std::uint8_t> bitmap;  // width * height
  };
  const RasterizedGlyph& Rasterized(char32_t codepoint, int size_px);
  int Advance(char32_t codepoint, int size_px) const;

  std::unordered_map<std::uint64_t, AtlasGlyph> glyphs_;  // in the current atlas
  std::unordered_map<std::string, AtlasGlyph> shapes_;    // in the current atlas
  std::unordered_map<std::uint64_t, RasterizedGlyph> rasterized_;
  mutable std::unordered_map<std::uint64_t, int> advances_;
  int shelf_x_ = 0, shelf_y_ = 0, shelf_height_ = 0;
};

/// Pixel size of a run of nominal size `size_px` (rounded so that measuring and drawing agree).
int RunPixelSize(const TextRun& run, double size_px);

}  // namespace subfdc::render
