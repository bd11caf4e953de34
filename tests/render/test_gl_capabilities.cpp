// RequireGlCapabilities on reported capabilities (no GL needed), and on the context this
// machine's Mesa actually gives (llvmpipe: OpenGL 4.5, GL_MAX_SAMPLES 4).
#include <gtest/gtest.h>

#include <string>

#include "render/gl_capabilities.h"
#include "render/offscreen_context.h"
#include "render/render_error.h"

namespace subfdc::render {
namespace {

GlCapabilities Reported(int major, int minor, int max_samples, int max_renderbuffer_px) {
  GlCapabilities c;
  c.major_version = major;
  c.minor_version = minor;
  c.max_samples = max_samples;
  c.max_renderbuffer_size_px = max_renderbuffer_px;
  c.version = std::to_string(major) + "." + std::to_string(minor) + " (Core Profile) Mesa";
  c.renderer = "test";
  return c;
}

std::string ErrorOf(const GlCapabilities& c) {
  try {
    RequireGlCapabilities(c);
  } catch (const ContextError& e) {
    return e.what();
  }
  return "";
}

TEST(GlCapabilities, AcceptsWhatTheFiguresNeed) {
  EXPECT_NO_THROW(RequireGlCapabilities(Reported(3, 3, 4, 200)));    // every minimum exactly
  EXPECT_NO_THROW(RequireGlCapabilities(Reported(4, 5, 4, 16384)));  // llvmpipe
  EXPECT_NO_THROW(RequireGlCapabilities(Reported(4, 0, 8, 8192)));   // minor below 3 is fine at 4.x
}

TEST(GlCapabilities, RefusesAVersionBelow33) {
  const std::string message = ErrorOf(Reported(3, 2, 4, 16384));
  EXPECT_NE(message.find("version 3.2"), std::string::npos) << message;
  EXPECT_NE(message.find("needs OpenGL 3.3"), std::string::npos) << message;
  // A pre-3.0 context cannot answer GL_MAJOR_VERSION, so the query leaves 0.
  EXPECT_THROW(RequireGlCapabilities(Reported(0, 0, 4, 16384)), ContextError);
  EXPECT_THROW(RequireGlCapabilities(Reported(2, 1, 4, 16384)), ContextError);
}

TEST(GlCapabilities, RefusesTooFewSamples) {
  // What Mesa's softpipe reports: OpenGL 3.3 core, GL_MAX_SAMPLES 1.
  const std::string message = ErrorOf(Reported(3, 3, 1, 16384));
  EXPECT_NE(message.find("GL_MAX_SAMPLES = 1"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 4"), std::string::npos) << message;
  EXPECT_NE(message.find("'test'"), std::string::npos) << "names the renderer: " << message;
  EXPECT_THROW(RequireGlCapabilities(Reported(4, 5, 3, 16384)), ContextError);
}

TEST(GlCapabilities, RefusesARenderbufferSmallerThanTheSmallestImage) {
  const std::string message = ErrorOf(Reported(4, 5, 4, 199));
  EXPECT_NE(message.find("GL_MAX_RENDERBUFFER_SIZE = 199"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 200"), std::string::npos) << message;
}

TEST(GlCapabilities, ThisMachinesContextReportsWhatItOffers) {
  const auto context = MakeOsMesaContext();
  CurrentContext current(*context);
  const GlCapabilities c = QueryGlCapabilities();
  EXPECT_GE(c.major_version * 10 + c.minor_version, 33) << c.version;
  EXPECT_GE(c.max_samples, 4);
  EXPECT_GE(c.max_renderbuffer_size_px, 8192);
  // GL_VERSION starts with "major.minor", the same numbers as GL_MAJOR/MINOR_VERSION.
  EXPECT_EQ(
      c.version.rfind(std::to_string(c.major_version) + "." + std::to_string(c.minor_version), 0),
      0u)
      << c.version;
  EXPECT_NO_THROW(RequireGlCapabilities(c));
}

}  // namespace
}  // namespace subfdc::render
