#include "render/gl_painter.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <cmath>
#include <cstring>
#include <string>

#include "render/render_error.h"

namespace subfdc::render {
namespace {

// Positions arrive in image pixels (y down) and are mapped to clip space here; glyph texel
// coordinates are normalized by the atlas size so the CPU side never needs it.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 position_px;
layout(location = 1) in vec2 texel;
layout(location = 2) in vec4 color;
uniform vec2 viewport_px;
out vec2 v_texel;
out vec4 v_color;
void main() {
  gl_Position = vec4(position_px.x / viewport_px.x * 2.0 - 1.0,
                     1.0 - position_px.y / viewport_px.y * 2.0, 0.0, 1.0);
  v_texel = texel;
  v_color = color;
})";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec2 v_texel;
in vec4 v_color;
uniform bool textured;
uniform sampler2D atlas;
out vec4 frag_color;
void main() {
  float coverage = 1.0;
  if (textured) coverage = texture(atlas, v_texel / vec2(textureSize(atlas, 0))).r;
  frag_color = vec4(v_color.rgb, v_color.a * coverage);
})";

unsigned Compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("shader does not compile: ") + log);
  }
  return shader;
}

void CheckGl(const char* step) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw RenderError(std::string("OpenGL error 0x") + std::to_string(error) + " in " + step);
  }
}

}  // namespace

GlPainter::GlPainter() {
  const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw RenderError("shader program does not link");
  location_viewport_ = glGetUniformLocation(program_, "viewport_px");
  location_textured_ = glGetUniformLocation(program_, "textured");
  location_atlas_ = glGetUniformLocation(program_, "atlas");

  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  constexpr GLsizei stride = sizeof(Vertex);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, u)));
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, r)));
  for (GLuint i = 0; i < 3; ++i) glEnableVertexAttribArray(i);

  glGenTextures(1, &atlas_texture_);
  glBindTexture(GL_TEXTURE_2D, atlas_texture_);
  // Glyph quads sit on whole pixels, so nearest sampling copies FreeType's coverage exactly.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  max_renderbuffer_size_ = max_size;
  GLint extensions = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
  for (GLint i = 0; i < extensions; ++i) {
    const auto* name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, i));
    if (name != nullptr && std::strcmp(name, "GL_MESA_pack_invert") == 0) pack_invert_ = true;
  }
  CheckGl("GlPainter setup");
}

GlPainter::~GlPainter() {
  glDeleteFramebuffers(1, &msaa_fbo_);
  glDeleteFramebuffers(1, &resolve_fbo_);
  glDeleteRenderbuffers(1, &msaa_color_);
  glDeleteRenderbuffers(1, &resolve_color_);
  glDeleteTextures(1, &atlas_texture_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void GlPainter::Resize(int width, int height) {
  if (width == width_ && height == height_) return;
  if (msaa_fbo_ == 0) {
    glGenFramebuffers(1, &msaa_fbo_);
    glGenFramebuffers(1, &resolve_fbo_);
    glGenRenderbuffers(1, &msaa_color_);
    glGenRenderbuffers(1, &resolve_color_);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kMsaaSamples, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("the multisample framebuffer of " + std::to_string(width) + "x" +
                      std::to_string(height) + " is incomplete");
  }
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("the resolve framebuffer is incomplete");
  }
  CheckGl("framebuffer allocation");
  width_ = width;
  height_ = height;
}

Image GlPainter::Paint(const Canvas& canvas, const GlyphAtlas& atlas, int width, int height,
                       Color background) {
  Resize(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  // Colour blends over the opaque background; destination alpha stays 1.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(background.r, background.g, background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  glUseProgram(program_);
  glUniform2f(location_viewport_, static_cast<float>(width), static_cast<float>(height));
  glUniform1i(location_atlas_, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, atlas_texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (atlas.size > 0) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas.size, atlas.size, 0, GL_RED, GL_UNSIGNED_BYTE,
                 atlas.coverage.data());
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  const auto& vertices = canvas.vertices();
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STREAM_DRAW);

  for (const Batch& batch : canvas.batches()) {
    if (batch.count == 0) continue;
    if (batch.clip) {
      // Scissor rectangles are whole pixels with GL's origin at the bottom left.
      const int x0 = static_cast<int>(std::floor(batch.clip->x));
      const int y0 = static_cast<int>(std::floor(batch.clip->y));
      const int x1 = static_cast<int>(std::ceil(batch.clip->right()));
      const int y1 = static_cast<int>(std::ceil(batch.clip->bottom()));
      glEnable(GL_SCISSOR_TEST);
      glScissor(x0, height - y1, x1 - x0, y1 - y0);
    } else {
      glDisable(GL_SCISSOR_TEST);
    }
    glUniform1i(location_textured_, batch.textured ? 1 : 0);
    glDrawArrays(GL_TRIANGLES, static_cast<GLint>(batch.first), static_cast<GLsizei>(batch.count));
  }
  glDisable(GL_SCISSOR_TEST);

  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (pack_invert_) glPixelStorei(GL_PACK_INVERT_MESA, GL_TRUE);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  if (pack_invert_) glPixelStorei(GL_PACK_INVERT_MESA, GL_FALSE);
  CheckGl("Paint");
  if (pack_invert_) return image;
  // GL rows run bottom to top; images run top to bottom.
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> swap(row);
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = image.rgba.data() + y * row;
    std::uint8_t* b = image.rgba.data() + (height - 1 - y) * row;
    std::memcpy(swap.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, swap.data(), row);
  }
  return image;
}

}  // namespace subfdc::render
