#include "render/renderer.h"

#include "render/gl_capabilities.h"
#include "render/gl_painter.h"
#include "render/png_codec.h"
#include "render/render_error.h"
#include "render/validate.h"

namespace subfdc::render {
namespace {

// Large enough for every glyph of a figure at pixel density 4 (about 120 glyphs of 4 sizes).
constexpr int kAtlasSizePx = 1024;

}  // namespace

Renderer::Renderer(const ContextFactory& make_context, const std::string& font_path) {
  try {
    context_ = make_context();
  } catch (const RenderError&) {
    throw;
  } catch (const std::exception& e) {
    throw ContextError(std::string("cannot create an offscreen GL context: ") + e.what());
  }
  if (context_ == nullptr) throw ContextError("the context factory returned no context");
  font_ = std::make_unique<Font>(font_path);
  CurrentContext current(*context_);
  // A context that lacks what the painter needs is as unusable as none: refuse it here, once,
  // rather than failing every figure later.
  RequireGlCapabilities(QueryGlCapabilities());
  painter_ = std::make_unique<GlPainter>();
}

Renderer::~Renderer() {
  if (painter_ == nullptr) return;
  try {
    // GL objects are deleted while their context is current.
    CurrentContext current(*context_);
    painter_.reset();
  } catch (...) {
    // Binding failed: the context's destruction frees its objects anyway.
  }
}

template <typename Draw>
Image Renderer::Paint(const RenderOptions& options, Draw&& draw) {
  if (options.width_px > painter_->max_renderbuffer_size() ||
      options.height_px > painter_->max_renderbuffer_size()) {
    throw RenderError("the image of " + std::to_string(options.width_px) + "x" +
                      std::to_string(options.height_px) + " px exceeds the GL limit of " +
                      std::to_string(painter_->max_renderbuffer_size()) + " px per side");
  }
  font_->ResetAtlas(kAtlasSizePx);
  Canvas canvas(*font_, options.thin_to_pixels);
  draw(canvas);
  CurrentContext current(*context_);
  return painter_->Paint(canvas, font_->atlas(), options.width_px, options.height_px,
                         palette::kBackground);
}

Image Renderer::RenderTrajectory(const TrajectoryFigureData& data, const RenderOptions& options) {
  Validate(options);
  Validate(data);
  const TrajectoryLayout layout = LayoutTrajectory(*font_, data, options);
  return Paint(options, [&](Canvas& c) {
    DrawFigureFrame(c, layout.frame);
    DrawTrajectory(c, layout, data);
  });
}

Image Renderer::RenderStatistics(const StatisticsFigureData& data, const RenderOptions& options) {
  Validate(options);
  Validate(data);
  const FigureLayout layout = LayoutStatistics(*font_, data, options);
  return Paint(options, [&](Canvas& c) {
    DrawFigureFrame(c, layout);
    DrawStatistics(c, layout, data);
  });
}

Image Renderer::RenderSweep(const SweepFigureData& data, const RenderOptions& options) {
  Validate(options);
  Validate(data);
  const FigureLayout layout = LayoutSweep(*font_, data, options);
  return Paint(options, [&](Canvas& c) {
    DrawFigureFrame(c, layout);
    DrawSweep(c, layout, data);
  });
}

Image Renderer::RenderStudy(const StudyFigureData& data, const RenderOptions& options) {
  Validate(options);
  Validate(data);
  const FigureLayout layout = LayoutStudy(*font_, data, options);
  return Paint(options, [&](Canvas& c) {
    DrawFigureFrame(c, layout);
    DrawStudy(c, layout, data);
  });
}

Image Renderer::RenderTimeSeries(const TimeSeriesFigureData& data, const RenderOptions& options) {
  Validate(options);
  Validate(data);
  const FigureLayout layout = LayoutTimeSeries(*font_, data, options);
  return Paint(options, [&](Canvas& c) {
    DrawFigureFrame(c, layout);
    DrawTimeSeries(c, layout, data);
  });
}

void Renderer::WarmUp(const RenderOptions& options) {
  // A few points per figure reach every state the painter uses: flat and textured batches,
  // clipped and unclipped, lines, joins, dashes, markers and text.
  TrajectoryFigureData trajectory;
  trajectory.basis = {{0, 0, 60}, {100, 20, 80}, {200, 80, 120}};
  trajectory.real = {{0, 0, 60}, {100, 25, 85}, {190, 90, 130}};
  trajectory.fault_point = trajectory.real[1];
  trajectory.detection_point = trajectory.real[2];
  RenderTrajectoryPng(trajectory, options);
  StatisticsFigureData statistics;
  statistics.groups = {{"a", "stern plane jam", {2, 4, 6}, {10, 12, 60}, {30, 30, 30}},
                       {"b", "rudder jam", {2, 4, 6}, {11, 9, 14}, {30, 30, 30}}};
  statistics.fault_time_s = 3;
  statistics.detection_time_s = 6;
  statistics.detected_class = "stern plane jam";
  RenderStatisticsPng(statistics, options);
  SweepFigureData sweep;
  sweep.runs = {{1, 3.0, SweepOutcome::kCorrect},
                {2, 4.0, SweepOutcome::kMisclassified},
                {3, -1.0, SweepOutcome::kPremature},
                {4, std::nullopt, SweepOutcome::kMissed}};
  RenderSweepPng(sweep, options);
  StudyFigureData study;
  study.series = {{"s", {10, 20, 30}, {2, 3, 5}}, {"t", {10, 20, 30}, {3, 4, 6}}};
  RenderStudyPng(study, options);
  TimeSeriesFigureData series;
  series.t_s = {0, 1, 2, 3};
  for (VehicleTimeSeries* v : {&series.basis, &series.real}) {
    for (std::vector<double>* channel : {&v->depth_m, &v->pitch_rad, &v->roll_rad, &v->yaw_rad,
                                         &v->rudder_rad, &v->stern_plane_rad, &v->bow_plane_rad}) {
      *channel = {0.0, 0.01, 0.03, 0.02};
    }
  }
  series.fault_time_s = 1;
  series.detection_time_s = 2;
  RenderTimeSeriesPng(series, options);
}

std::vector<std::uint8_t> Renderer::RenderTrajectoryPng(const TrajectoryFigureData& data,
                                                        const RenderOptions& options) {
  return EncodePng(RenderTrajectory(data, options));
}
std::vector<std::uint8_t> Renderer::RenderStatisticsPng(const StatisticsFigureData& data,
                                                        const RenderOptions& options) {
  return EncodePng(RenderStatistics(data, options));
}
std::vector<std::uint8_t> Renderer::RenderSweepPng(const SweepFigureData& data,
                                                   const RenderOptions& options) {
  return EncodePng(RenderSweep(data, options));
}
std::vector<std::uint8_t> Renderer::RenderStudyPng(const StudyFigureData& data,
                                                   const RenderOptions& options) {
  return EncodePng(RenderStudy(data, options));
}
std::vector<std::uint8_t> Renderer::RenderTimeSeriesPng(const TimeSeriesFigureData& data,
                                                        const RenderOptions& options) {
  return EncodePng(RenderTimeSeries(data, options));
}

}  // namespace subfdc::render
