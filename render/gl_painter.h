#pragma once

#include "render/canvas.h"
#include "render/image.h"
#include "render/text.h"

namespace subfdc::render {

/// Samples per pixel of the multisample framebuffer (GL_MAX_SAMPLES is 4 on llvmpipe; OSMesa has
/// no multisample visual: docs/design-notes.md#osmesa).
inline constexpr int kMsaaSamples = 4;

/// Draws a Canvas with OpenGL into a 4x multisample framebuffer, resolves it with a blit and
/// reads the pixels back. Owns its GL objects, so it must be created, used and destroyed while
/// its context is current.
class GlPainter {
 public:
  GlPainter();
  ~GlPainter();
  GlPainter(const GlPainter&) = delete;
  GlPainter& operator=(const GlPainter&) = delete;

  /// Renders `canvas` over an opaque `background`; `atlas` is the glyph texture its text uses.
  Image Paint(const Canvas& canvas, const GlyphAtlas& atlas, int width, int height,
              Color background);

  /// GL_MAX_RENDERBUFFER_SIZE of the context (the hard ceiling of an image side).
  int max_renderbuffer_size() const { return max_renderbuffer_size_; }

 private:
  void Resize(int width, int height);

  unsigned program_ = 0, vao_ = 0, vbo_ = 0, atlas_texture_ = 0;
  unsigned msaa_fbo_ = 0, msaa_color_ = 0, resolve_fbo_ = 0, resolve_color_ = 0;
  int location_viewport_ = -1, location_textured_ = -1, location_atlas_ = -1;
  int width_ = 0, height_ = 0;
  int max_renderbuffer_size_ = 0;
  // GL_MESA_pack_invert: glReadPixels returns rows top to bottom, which saves flipping the image.
  bool pack_invert_ = false;
};

}  // namespace subfdc::render
