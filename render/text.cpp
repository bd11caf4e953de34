#include "render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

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
    impl_->SetSize(RunPixelSize(run, size_px));
    for (char32_t cp : run.text) {
      extent.width += std::lround(static_cast<double>(impl_->Load(cp, false)->advance.x) / 64.0);
    }
  }
  return extent;
}

void Font::ResetAtlas(int atlas_size) {
  atlas_.size = atlas_size;
  atlas_.coverage.assign(static_cast<std::size_t>(atlas_size) * atlas_size, 0);
  glyphs_.clear();
  shelf_x_ = shelf_y_ = shelf_height_ = 0;
}

const AtlasGlyph& Font::Glyph(char32_t codepoint, int size_px) {
  const std::uint64_t key = (static_cast<std::uint64_t>(size_px) << 32) | codepoint;
  if (auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;
  impl_->SetSize(size_px);
  const FT_GlyphSlot slot = impl_->Load(codepoint, true);
  const FT_Bitmap& bitmap = slot->bitmap;
  AtlasGlyph glyph;
  glyph.width = static_cast<int>(bitmap.width);
  glyph.height = static_cast<int>(bitmap.rows);
  glyph.bearing_x = slot->bitmap_left;
  glyph.bearing_y = slot->bitmap_top;
  glyph.advance = static_cast<int>(std::lround(static_cast<double>(slot->advance.x) / 64.0));
  // One texel of empty border around each glyph keeps neighbours out of its samples.
  const int w = glyph.width + 1, h = glyph.height + 1;
  if (shelf_x_ + w > atlas_.size) {
    shelf_x_ = 0;
    shelf_y_ += shelf_height_;
    shelf_height_ = 0;
  }
  if (w > atlas_.size || shelf_y_ + h > atlas_.size) {
    throw RenderError("the glyph atlas of " + std::to_string(atlas_.size) + " px is full");
  }
  glyph.atlas_x = shelf_x_;
  glyph.atlas_y = shelf_y_;
  for (int row = 0; row < glyph.height; ++row) {
    const unsigned char* src = bitmap.buffer + row * bitmap.pitch;
    std::copy(src, src + glyph.width,
              atlas_.coverage.begin() +
                  static_cast<std::ptrdiff_t>(glyph.atlas_y + row) * atlas_.size + glyph.atlas_x);
  }
  shelf_x_ += w;
  shelf_height_ = std::max(shelf_height_, h);
  return glyphs_.emplace(key, glyph).first->second;
}

}  // namespace subfdc::render
