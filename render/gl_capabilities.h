#pragma once

#include <string>

namespace subfdc::render {

/// What an OpenGL context offers, as far as the painter cares. A context can exist and still
/// lack these: Mesa's softpipe driver (GALLIUM_DRIVER=softpipe, or a Mesa built without LLVM)
/// gives OpenGL 3.3 core with GL_MAX_SAMPLES = 1, so the 4x multisample framebuffer cannot be
/// allocated and every figure would fail.
struct GlCapabilities {
  int major_version = 0;  ///< GL_MAJOR_VERSION (0 when the context cannot report it: GL < 3.0)
  int minor_version = 0;  ///< GL_MINOR_VERSION
  int max_samples = 0;    ///< GL_MAX_SAMPLES
  int max_renderbuffer_size_px = 0;  ///< GL_MAX_RENDERBUFFER_SIZE
  std::string version;               ///< GL_VERSION, for messages
  std::string renderer;              ///< GL_RENDERER, for messages
};

/// Reads the capabilities of the context current on the calling thread; clears any GL error the
/// queries raised (a pre-3.0 context rejects GL_MAJOR_VERSION).
GlCapabilities QueryGlCapabilities();

/// Throws ContextError unless `c` is enough for the renderer: OpenGL 3.3 (the shaders are
/// `#version 330 core`), GL_MAX_SAMPLES >= kMsaaSamples (the multisample framebuffer) and
/// GL_MAX_RENDERBUFFER_SIZE >= kMinImageSidePx (the smallest image). The message names the
/// renderer, the value and the rule.
void RequireGlCapabilities(const GlCapabilities& c);

}  // namespace subfdc::render
