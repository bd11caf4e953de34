#pragma once
// Plots of finished jobs: rendered offscreen on first request (experiment's figure inputs into
// render::Renderer), then served from the job's cache, and with a JobDatabase also kept as files
// beside it (read back after a restart instead of rendering again).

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
/// render::ContextError without a GL context, RegenerationError (server/restored_results.h).
/// `files` may be null (plots are kept in memory only).
PlotResult RunPlot(RunJob& job, const std::string& figure, RendererPool& renderers,
                   JobDatabase* files);

/// sweep.png of a sweep, study.png of a parameter study (a noise study has none), and of a sweep
/// flown with recovery also recovery_depth.png and recovery_heading.png
/// (experiment::RecoveryFigure); a restored
/// campaign is regenerated on `threads` threads when its plot was not stored, keeping a recorded
/// basis run of at most `max_basis_record_bytes` (experiment::CampaignOptions).
PlotResult CampaignPlot(CampaignJob& job, const std::string& figure, RendererPool& renderers,
                        JobDatabase* files, int threads, std::size_t max_basis_record_bytes);

}  // namespace subfdc::server
