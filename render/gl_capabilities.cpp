#include "render/gl_capabilities.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include "render/figure_data.h"
#include "render/gl_painter.h"
#include "render/render_error.h"

namespace subfdc::render {
namespace {

constexpr int kRequiredMajor = 3;
constexpr int kRequiredMinor = 3;

std::string GlString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s == nullptr ? std::string("(unknown)") : std::string(reinterpret_cast<const char*>(s));
}

std::string Describe(const GlCapabilities& c) {
  return "the OpenGL context of '" + c.renderer + "' (GL_VERSION '" + c.version + "')";
}

}  // namespace

GlCapabilities QueryGlCapabilities() {
  GlCapabilities c;
  c.version = GlString(GL_VERSION);
  c.renderer = GlString(GL_RENDERER);
  glGetIntegerv(GL_MAJOR_VERSION, &c.major_version);
  glGetIntegerv(GL_MINOR_VERSION, &c.minor_version);
  glGetIntegerv(GL_MAX_SAMPLES, &c.max_samples);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &c.max_renderbuffer_size_px);
  while (glGetError() != GL_NO_ERROR) {
  }
  return c;
}

void RequireGlCapabilities(const GlCapabilities& c) {
  if (c.major_version < kRequiredMajor ||
      (c.major_version == kRequiredMajor && c.minor_version < kRequiredMinor)) {
    throw ContextError(Describe(c) + " reports version " + std::to_string(c.major_version) + "." +
                       std::to_string(c.minor_version) + ": the renderer needs OpenGL " +
                       std::to_string(kRequiredMajor) + "." + std::to_string(kRequiredMinor) +
                       " or later");
  }
  if (c.max_samples < kMsaaSamples) {
    throw ContextError(Describe(c) + " has GL_MAX_SAMPLES = " + std::to_string(c.max_samples) +
                       ": the renderer needs at least " + std::to_string(kMsaaSamples) +
                       " (its multisample framebuffer)");
  }
  if (c.max_renderbuffer_size_px < kMinImageSidePx) {
    throw ContextError(Describe(c) + " has GL_MAX_RENDERBUFFER_SIZE = " +
                       std::to_string(c.max_renderbuffer_size_px) +
                       ": the renderer needs at least " + std::to_string(kMinImageSidePx) +
                       " px (the smallest image side)");
  }
}

}  // namespace subfdc::render
