#include <GL/osmesa.h>

#include <array>
#include <vector>

#include "render/offscreen_context.h"
#include "render/render_error.h"

namespace subfdc::render {
namespace {

class OsMesaContext final : public OffscreenContext {
 public:
  OsMesaContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) {
      throw ContextError("OSMesa cannot create an OpenGL 3.3 core context");
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }

  void MakeCurrent() override {
    // The default framebuffer is a token 1x1 buffer: every figure is drawn into FBOs.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw ContextError("OSMesaMakeCurrent failed");
    }
  }
  void Release() override { OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0); }

 private:
  OSMesaContext context_ = nullptr;
  std::array<unsigned char, 4> buffer_{};
};

}  // namespace

std::unique_ptr<OffscreenContext> MakeOsMesaContext() {
  return std::make_unique<OsMesaContext>();
}

}  // namespace subfdc::render
