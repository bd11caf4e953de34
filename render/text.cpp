#include "render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H

#include <algorithm>
#include <cmath>
#include <tuple>

#include "render/render_error.h"

namespace subfdc::render {
namespace {

constexpr double kScriptScale = 0.7;
constexpr double kSubscriptShift = 0.22;
constexpr double kSuperscriptShift = -0.38;

// Decodes one UTF-8 sequence starting at s[i]; advances i. Malformed input yields U+FFFD.
char32_t DecodeUtf8(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  int extra = 0;
  char32_t cp = 0;
  if (lead < 0x80) {
    ++i;
    return lead;
  } else if ((lead & 0xE0) == 0xC0) {
    extra = 1;
    cp = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    extra = 2;
    cp = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    extra = 3;
    cp = lead & 0x07;
  } else {
    ++i;
    return U'\uFFFD';
  }
  for (int k = 1; k <= extra; ++k) {
    if (i + k >= s.size() || (byte(i + k) & 0xC0) != 0x80) {
      i += k;
      return U'\uFFFD';
    }
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  i += extra + 1;
  return cp;
}

}  // namespace

std::vector<TextRun> ParseMarkup(const std::string& utf8) {
  std::vector<TextRun> runs(1);
  std::size_t i = 0;
  bool in_script = false;
  while (i < utf8.size()) {
    const char c = utf8[i];
    if (!in_script && (c == '_' || c == '^') && i + 1 < utf8.size() && utf8[i + 1] == '{') {
      TextRun script;
      script.scale = kScriptScale;
      script.baseline_shift = c == '_' ? kSubscriptShift : kSuperscriptShift;
      runs.push_back(script);
      in_script = true;
      i += 2;
      continue;
    }
    if (in_script && c == '}') {
      runs.emplace_back();
      in_script = false;
      ++i;
      continue;
    }
    runs.back().text.push_back(DecodeUtf8(utf8, i));
  }
  std::erase_if(runs, [](const TextRun& r) { return r.text.empty(); });
  return runs;
}

int RunPixelSize(const TextRun& run, double size_px) {
  return std::max(1, static_cast<int>(std::lround(size_px * run.scale)));
}

struct Font::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int current_size = -1;

  void SetSize(int px) {
    if (px == current_size) return;
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px)) != 0) {
      throw RenderError("FreeType cannot set a pixel size of " + std::to_string(px));
    }
    current_size = px;
  }
  // Loads and (if render) rasterizes a glyph at the current size.
  FT_GlyphSlot Load(char32_t cp, bool render) {
    FT_UInt index = FT_Get_Char_Index(face, cp);
    if (index == 0) index = FT_Get_Char_Index(face, U'\uFFFD');
    const FT_Int32 flags = FT_LOAD_DEFAULT | (render ? FT_LOAD_RENDER : 0);
    if (FT_Load_Glyph(face, index, flags) != 0) {
      throw RenderError("FreeType cannot load the glyph U+" + std::to_string(cp));
    }
    return face->glyph;
  }
};

Font::Font(const std::string& path) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library) != 0) throw RenderError("FreeType does not initialize");
  if (FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face) != 0) {
    FT_Done_FreeType(impl_->library);
    throw RenderError("cannot load the font '" + path +
                      "' (Debian package fonts-dejavu-core provides DejaVu Sans)");
  }
}

Font::~Font() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->library);
}

TextExtent Font::Measure(const std::string& utf8, double size_px) const {
  TextExtent extent;
  const int base_px = std::max(1, static_cast<int>(std::lround(size_px)));
  impl_->SetSize(base_px);
  extent.ascent = static_cast<double>(impl_->face->size->metrics.ascender) / 64.0;
  extent.descent = -static_cast<double>(impl_->face->size->metrics.descender) / 64.0;
  for (const TextRun& run : ParseMarkup(utf8)) {
    const int px = RunPixelSize(run, size_px);
    for (char32_t cp : run.text) extent.width += Advance(cp, px);
  }
  return extent;
}

namespace {
std::uint64_t GlyphKey(char32_t codepoint, int size_px) {
  return (static_cast<std::uint64_t>(size_px) << 32) | codepoint;
}
}  // namespace

int Font::Advance(char32_t codepoint, int size_px) const {
  const std::uint64_t key = GlyphKey(codepoint, size_px);
  if (auto it = advances_.find(key); it != advances_.end()) return it->second;
  impl_->SetSize(size_px);
  const int advance = static_cast<int>(
      std::lround(static_cast<double>(impl_->Load(codepoint, false)->advance.x) / 64.0));
  advances_.emplace(key, advance);
  return advance;
}

const Font::RasterizedGlyph& Font::Rasterized(char32_t codepoint, int size_px) {
  const std::uint64_t key = GlyphKey(codepoint, size_px);
  if (auto it = rasterized_.find(key); it != rasterized_.end()) return it->second;
  impl_->SetSize(size_px);
  const FT_GlyphSlot slot = impl_->Load(codepoint, true);
  const FT_Bitmap& bitmap = slot->bitmap;
  RasterizedGlyph r;
  r.metrics.width = static_cast<int>(bitmap.width);
  r.metrics.height = static_cast<int>(bitmap.rows);
  r.metrics.bearing_x = slot->bitmap_left;
  r.metrics.bearing_y = slot->bitmap_top;
  r.metrics.advance = static_cast<int>(std::lround(static_cast<double>(slot->advance.x) / 64.0));
  r.bitmap.resize(static_cast<std::size_t>(r.metrics.width) * r.metrics.height);
  for (int row = 0; row < r.metrics.height; ++row) {
    const unsigned char* src = bitmap.buffer + row * bitmap.pitch;
    std::copy(src, src + r.metrics.width,
              r.bitmap.begin() + static_cast<std::ptrdiff_t>(row) * r.metrics.width);
  }
  return rasterized_.emplace(key, std::move(r)).first->second;
}

void Font::ResetAtlas(int atlas_size) {
  atlas_.size = atlas_size;
  atlas_.coverage.assign(static_cast<std::size_t>(atlas_size) * atlas_size, 0);
  glyphs_.clear();
  shapes_.clear();
  shelf_x_ = shelf_y_ = shelf_height_ = 0;
}

const AtlasGlyph& Font::Glyph(char32_t codepoint, int size_px) {
  const std::uint64_t key = GlyphKey(codepoint, size_px);
  if (auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;
  const RasterizedGlyph& r = Rasterized(codepoint, size_px);
  AtlasGlyph glyph = r.metrics;
  std::tie(glyph.atlas_x, glyph.atlas_y) =
      Place(r.bitmap.data(), glyph.width, glyph.width, glyph.height);
  return glyphs_.emplace(key, glyph).first->second;
}

const AtlasGlyph& Font::Shape(const std::string& key,
                              const std::vector<std::vector<Vec2>>& contours) {
  if (auto it = shapes_.find(key); it != shapes_.end()) return it->second;
  // The bitmap covers the contours' bounding box in whole pixels around the centre pixel, whose
  // centre is (0.5, 0.5) in pixel units from that pixel's top-left corner.
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  std::size_t n_points = 0;
  for (const auto& c : contours) {
    for (const Vec2& p : c) {
      x_lo = std::min(x_lo, p.x + 0.5), x_hi = std::max(x_hi, p.x + 0.5);
      y_lo = std::min(y_lo, p.y + 0.5), y_hi = std::max(y_hi, p.y + 0.5);
    }
    n_points += c.size();
  }
  AtlasGlyph shape;
  if (n_points == 0) return shapes_.emplace(key, shape).first->second;
  const int left = static_cast<int>(std::floor(x_lo)), top = static_cast<int>(std::floor(y_lo));
  shape.width = static_cast<int>(std::ceil(x_hi)) - left;
  shape.height = static_cast<int>(std::ceil(y_hi)) - top;
  shape.bearing_x = left;
  shape.bearing_y = top;
  FT_Outline outline;
  if (FT_Outline_New(impl_->library, static_cast<FT_UInt>(n_points),
                     static_cast<FT_Int>(contours.size()), &outline) != 0) {
    throw RenderError("FreeType cannot allocate an outline of " + std::to_string(n_points) +
                      " points");
  }
  // FreeType's y runs up from the bitmap's bottom edge, in 26.6 fixed point.
  std::size_t k = 0;
  for (std::size_t c = 0; c < contours.size(); ++c) {
    for (const Vec2& p : contours[c]) {
      outline.points[k].x = std::lround((p.x + 0.5 - left) * 64.0);
      outline.points[k].y = std::lround((shape.height - (p.y + 0.5 - top)) * 64.0);
      outline.tags[k] = FT_CURVE_TAG_ON;
      ++k;
    }
    outline.contours[c] = static_cast<short>(k - 1);
  }
  std::vector<unsigned char> coverage(static_cast<std::size_t>(shape.width) * shape.height, 0);
  FT_Bitmap bitmap{};
  bitmap.width = static_cast<unsigned>(shape.width);
  bitmap.rows = static_cast<unsigned>(shape.height);
  bitmap.pitch = shape.width;
  bitmap.buffer = coverage.data();
  bitmap.pixel_mode = FT_PIXEL_MODE_GRAY;
  bitmap.num_grays = 256;
  const FT_Error error = FT_Outline_Get_Bitmap(impl_->library, &outline, &bitmap);
  FT_Outline_Done(impl_->library, &outline);
  if (error != 0) throw RenderError("FreeType cannot rasterize the shape '" + key + "'");
  std::tie(shape.atlas_x, shape.atlas_y) =
      Place(coverage.data(), shape.width, shape.width, shape.height);
  return shapes_.emplace(key, shape).first->second;
}

std::pair<int, int> Font::Place(const unsigned char* rows, int pitch, int width, int height) {
  // One texel of empty border around each bitmap keeps neighbours out of its samples.
  const int w = width + 1, h = height + 1;
  if (shelf_x_ + w > atlas_.size) {
    shelf_x_ = 0;
    shelf_y_ += shelf_height_;
    shelf_height_ = 0;
  }
  if (w > atlas_.size || shelf_y_ + h > atlas_.size) {
    throw RenderError("the glyph atlas of " + std::to_string(atlas_.size) + " px is full");
  }
  const int x = shelf_x_, y = shelf_y_;
  for (int row = 0; row < height; ++row) {
    const unsigned char* src = rows + static_cast<std::ptrdiff_t>(row) * pitch;
    std::copy(src, src + width,
              atlas_.coverage.begin() + static_cast<std::ptrdiff_t>(y + row) * atlas_.size + x);
  }
  shelf_x_ += w;
  shelf_height_ = std::max(shelf_height_, h);
  return {x, y};
}

}  // namespace subfdc::render
