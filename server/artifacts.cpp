#include "server/artifacts.h"

#include "experiment/figure_inputs.h"

namespace subfdc::server {

namespace {

// The cached PNG, or the one `render` makes (cached for the next request). Two requests that
// race both render; the bytes are identical (render/ is deterministic), the first one is kept.
template <typename Render>
PlotResult Cached(Job& job, const std::string& figure, Render&& render) {
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    const auto it = job.plots.find(figure);
    if (it != job.plots.end()) {
      return {PlotError::kNone, std::make_shared<const std::vector<std::uint8_t>>(it->second)};
    }
  }
  std::vector<std::uint8_t> png = render();
  std::lock_guard<std::mutex> lock(job.mutex);
  const auto [it, inserted] = job.plots.emplace(figure, std::move(png));
  return {PlotError::kNone, std::make_shared<const std::vector<std::uint8_t>>(it->second)};
}

}  // namespace

PlotResult RunPlot(RunJob& job, const std::string& figure, RendererPool& renderers) {
  if (figure != "trajectory.png" && figure != "statistics.png" && figure != "timeseries.png") {
    return {PlotError::kUnknownFigure, nullptr};
  }
  std::shared_ptr<const experiment::RunResult> result;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    result = job.result;
  }
  if (!result) return {PlotError::kNotFinished, nullptr};
  const render::RenderOptions options;
  return Cached(job, figure, [&] {
    std::vector<std::uint8_t> png;
    renderers.With([&](render::Renderer& r) {
      if (figure == "trajectory.png") {
        png = r.RenderTrajectoryPng(experiment::TrajectoryFigure(*result), options);
      } else if (figure == "statistics.png") {
        png = r.RenderStatisticsPng(experiment::StatisticsFigure(*result, job.request.detector),
                                    options);
      } else {
        png = r.RenderTimeSeriesPng(experiment::TimeSeriesFigure(*result), options);
      }
    });
    return png;
  });
}

PlotResult CampaignPlot(CampaignJob& job, const std::string& figure, RendererPool& renderers) {
  const bool sweep = job.spec.kind.index() == 0 && figure == "sweep.png";
  const bool study = job.spec.kind.index() == 1 && figure == "study.png";
  if (!sweep && !study) return {PlotError::kUnknownFigure, nullptr};
  std::shared_ptr<const experiment::CampaignResult> result;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (job.state == JobState::kSucceeded) result = job.result;
  }
  if (!result) return {PlotError::kNotFinished, nullptr};
  const render::RenderOptions options;
  return Cached(job, figure, [&] {
    std::vector<std::uint8_t> png;
    renderers.With([&](render::Renderer& r) {
      png = sweep ? r.RenderSweepPng(experiment::SweepFigure(*result), options)
                  : r.RenderStudyPng(experiment::StudyFigure(*result), options);
    });
    return png;
  });
}

}  // namespace subfdc::server
