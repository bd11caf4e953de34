// Renderer construction under Mesa settings that make its context unusable. Mesa reads its
// environment once per process (when the driver loads), so each case forks a child that sets
// the variables, constructs a Renderer and reports how that went; this process never touches
// GL itself. Its own executable (not render_tests), so no earlier test has loaded a driver.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "render/figure_data.h"
#include "render/render_error.h"
#include "render/renderer.h"

namespace subfdc::render {
namespace {

enum Outcome { kConstructed = 0, kContextError = 1, kOtherRenderError = 2, kOtherException = 3 };

struct ChildReport {
  bool exited = false;  // false: the child died of a signal (a crash inside Mesa)
  int outcome = -1;
  std::string message;
};

/// Constructs a Renderer in a forked child after setting `env` there.
ChildReport ConstructRendererWith(const std::vector<std::pair<const char*, const char*>>& env,
                                  const std::string& font_path = kDefaultFontPath) {
  int fds[2];
  if (pipe(fds) != 0) ADD_FAILURE() << "pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    for (const auto& [name, value] : env) setenv(name, value, 1);
    int outcome = kOtherException;
    std::string message;
    try {
      Renderer renderer(MakeOsMesaContext, font_path);
      outcome = kConstructed;
    } catch (const ContextError& e) {
      outcome = kContextError;
      message = e.what();
    } catch (const RenderError& e) {
      outcome = kOtherRenderError;
      message = e.what();
    } catch (const std::exception& e) {
      message = e.what();
    }
    const ssize_t written = write(fds[1], message.data(), message.size());
    _exit(written == static_cast<ssize_t>(message.size()) ? outcome : kOtherException);
  }
  close(fds[1]);
  ChildReport report;
  char buffer[512];
  ssize_t n;
  while ((n = read(fds[0], buffer, sizeof buffer)) > 0) report.message.append(buffer, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  report.exited = WIFEXITED(status);
  if (report.exited) report.outcome = WEXITSTATUS(status);
  return report;
}

TEST(ContextFailure, TheDefaultContextConstructs) {
  // The control: the failures below come from the variables, not from the fork.
  const ChildReport r = ConstructRendererWith({});
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.outcome, kConstructed) << r.message;
}

TEST(ContextFailure, SoftpipeLacksMultisamplingAndIsAContextError) {
  // Mesa's softpipe: a 3.3 core context with GL_MAX_SAMPLES = 1.
  const ChildReport r = ConstructRendererWith({{"GALLIUM_DRIVER", "softpipe"}});
  ASSERT_TRUE(r.exited) << "the child crashed";
  EXPECT_EQ(r.outcome, kContextError) << r.message;
  EXPECT_NE(r.message.find("softpipe"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("GL_MAX_SAMPLES = 1"), std::string::npos) << r.message;
}

TEST(ContextFailure, AGlVersionBelow33IsAContextError) {
  // Mesa then refuses the 3.3 core context: OSMesaCreateContextAttribs returns null.
  for (const char* version : {"3.2", "3.0", "2.1"}) {
    const ChildReport r = ConstructRendererWith({{"MESA_GL_VERSION_OVERRIDE", version}});
    ASSERT_TRUE(r.exited) << version << ": the child crashed";
    EXPECT_EQ(r.outcome, kContextError) << version << ": " << r.message;
    EXPECT_NE(r.message.find("3.3 core"), std::string::npos) << r.message;
  }
}

TEST(ContextFailure, AMissingFontIsARenderErrorNotAContextError) {
  // The renderer's other construction failure: the server treats both as "cannot render now",
  // but render/ keeps them apart.
  const ChildReport r = ConstructRendererWith({}, "/nonexistent/DejaVuSans.ttf");
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.outcome, kOtherRenderError) << r.message;
  EXPECT_NE(r.message.find("/nonexistent/DejaVuSans.ttf"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace subfdc::render
