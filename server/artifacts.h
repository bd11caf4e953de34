#pragma once
// Plots of finished jobs: rendered offscreen on first request (experiment's figure inputs into
// render::Renderer), then served from the job's cache.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/jobs.h"
#include "server/renderer_pool.h"

namespace subfdc::server {

/// Why a plot is not there.
enum class PlotError { kNone, kUnknownFigure, kNotFinished };

struct PlotResult {
  PlotError error = PlotError::kNone;
  std::shared_ptr<const std::vector<std::uint8_t>> png;
};

/// trajectory.png, statistics.png or timeseries.png of a succeeded run. Throws
/// render::ContextError without a GL context.
PlotResult RunPlot(RunJob& job, const std::string& figure, RendererPool& renderers);

/// sweep.png of a sweep, study.png of a parameter study (a noise study has none).
PlotResult CampaignPlot(CampaignJob& job, const std::string& figure, RendererPool& renderers);

}  // namespace subfdc::server
