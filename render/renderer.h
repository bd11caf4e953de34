#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/figure_data.h"
#include "render/figures.h"
#include "render/image.h"
#include "render/offscreen_context.h"
#include "render/text.h"

namespace subfdc::render {

class GlPainter;

/// Draws the project's figures offscreen and returns them as pixels or PNG bytes.
///
/// Thread model: a Renderer owns one GL context and one FreeType face, neither of which may be
/// used by two threads at once. Use one Renderer per rendering thread (the server keeps one per
/// worker). Each call binds the context to the calling thread and releases it on return, so a
/// Renderer may move between threads between calls (a pool handing renderers out), but calls on
/// one Renderer must never overlap. Different Renderers render concurrently.
///
/// Determinism: the same input and options give the same bytes (the glyph atlas is rebuilt per
/// figure, nothing depends on earlier calls, and llvmpipe rasterizes deterministically).
///
/// Errors: every failure is a RenderError; ContextError (a subclass) when no GL context can be
/// made or it lacks what the figures need (RequireGlCapabilities), which the constructor throws
/// instead of aborting or failing every figure later.
class Renderer {
 public:
  /// Creates the context with `make_context` (OSMesa by default) and loads the font.
  explicit Renderer(const ContextFactory& make_context = MakeOsMesaContext,
                    const std::string& font_path = kDefaultFontPath);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image RenderTrajectory(const TrajectoryFigureData& data, const RenderOptions& options);
  Image RenderStatistics(const StatisticsFigureData& data, const RenderOptions& options);
  Image RenderSweep(const SweepFigureData& data, const RenderOptions& options);
  Image RenderStudy(const StudyFigureData& data, const RenderOptions& options);
  Image RenderTimeSeries(const TimeSeriesFigureData& data, const RenderOptions& options);

  std::vector<std::uint8_t> RenderTrajectoryPng(const TrajectoryFigureData& data,
                                                const RenderOptions& options);
  std::vector<std::uint8_t> RenderStatisticsPng(const StatisticsFigureData& data,
                                                const RenderOptions& options);
  std::vector<std::uint8_t> RenderSweepPng(const SweepFigureData& data,
                                           const RenderOptions& options);
  std::vector<std::uint8_t> RenderStudyPng(const StudyFigureData& data,
                                           const RenderOptions& options);
  std::vector<std::uint8_t> RenderTimeSeriesPng(const TimeSeriesFigureData& data,
                                                const RenderOptions& options);

  /// Draws one small figure of each kind at `options` and discards them, so that llvmpipe has
  /// compiled the shader variants the figures use (~250-370 ms the first time in a context), the
  /// framebuffers have that size and the driver's code is paged in: the next figure costs what a
  /// figure costs. For a server to call at start-up, before the first request. Throws like the
  /// Render calls.
  void WarmUp(const RenderOptions& options = {});

  /// The font the layouts measure with (for LayoutStatistics etc. in tests and callers that
  /// want to know where things land).
  const Font& font() const { return *font_; }

 private:
  template <typename Draw>
  Image Paint(const RenderOptions& options, Draw&& draw);

  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<Font> font_;
  std::unique_ptr<GlPainter> painter_;
};

}  // namespace subfdc::render
