#pragma once

#include <functional>
#include <memory>

namespace subfdc::render {

/// An OpenGL 3.3 core context with no window or display. The renderer draws into its own
/// framebuffer objects, so the context needs no default framebuffer of any particular size.
///
/// One implementation today (OSMesa, Mesa's llvmpipe). Upstream Mesa removed OSMesa in 25.1; the
/// replacement is EGL on EGL_MESA_platform_surfaceless (-lEGL -lOpenGL) behind this same interface.
class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  /// Binds the context to the calling thread; throws ContextError on failure.
  virtual void MakeCurrent() = 0;
  /// Unbinds it, so that another thread may bind it next.
  virtual void Release() = 0;
};

/// Creates an OSMesa context (OpenGL 3.3 core); throws ContextError if Mesa cannot make one.
std::unique_ptr<OffscreenContext> MakeOsMesaContext();

/// How a Renderer obtains its context; tests substitute one that fails.
using ContextFactory = std::function<std::unique_ptr<OffscreenContext>()>;

/// Binds a context for the lifetime of the guard.
class CurrentContext {
 public:
  explicit CurrentContext(OffscreenContext& c) : context_(c) { context_.MakeCurrent(); }
  ~CurrentContext() { context_.Release(); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;

 private:
  OffscreenContext& context_;
};

}  // namespace subfdc::render
