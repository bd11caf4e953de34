#include "server/artifacts.h"

#include "experiment/figure_inputs.h"
#include "server/log.h"
#include "server/restored_results.h"

namespace subfdc::server {

namespace {

// The cached PNG, the stored file, or the one `render` makes (cached and stored for the next
// request). Two requests that race both render; the bytes are identical (render/ is
// deterministic), the first one is kept.
template <typename Render>
PlotResult Cached(Job& job, const std::string& figure, JobDatabase* files, Render&& render) {
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    const auto it = job.plots.find(figure);
    if (it != job.plots.end()) {
      return {PlotError::kNone, std::make_shared<const std::vector<std::uint8_t>>(it->second)};
    }
  }
  std::optional<std::vector<std::uint8_t>> stored;
  if (files) stored = files->ReadArtifact(job.id, figure);
  std::vector<std::uint8_t> png = stored ? std::move(*stored) : render();
  if (files && !stored) {
    try {
      files->WriteArtifact(job.id, figure, png);
    } catch (const StorageError& e) {
      LogEvent("storage_error", {{"id", job.id}, {"what", e.what()}});  // still served
    }
  }
  std::lock_guard<std::mutex> lock(job.mutex);
  const auto [it, inserted] = job.plots.emplace(figure, std::move(png));
  return {PlotError::kNone, std::make_shared<const std::vector<std::uint8_t>>(it->second)};
}

bool Succeeded(const Job& job) {
  std::lock_guard<std::mutex> lock(job.mutex);
  return job.state == JobState::kSucceeded;
}

}  // namespace

PlotResult RunPlot(RunJob& job, const std::string& figure, RendererPool& renderers,
                   JobDatabase* files) {
  if (figure != "trajectory.png" && figure != "statistics.png" && figure != "timeseries.png") {
    return {PlotError::kUnknownFigure, nullptr};
  }
  if (!Succeeded(job)) return {PlotError::kNotFinished, nullptr};
  const render::RenderOptions options;
  return Cached(job, figure, files, [&] {
    const auto result = RunResultOf(job);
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

PlotResult CampaignPlot(CampaignJob& job, const std::string& figure, RendererPool& renderers,
                        JobDatabase* files, int threads, std::size_t max_basis_record_bytes) {
  const bool is_sweep = std::holds_alternative<experiment::FaultTimeSweep>(job.spec.kind);
  const bool sweep = is_sweep && figure == "sweep.png";
  const bool study =
      std::holds_alternative<experiment::ParameterStudy>(job.spec.kind) && figure == "study.png";
  const bool recovery = is_sweep && job.spec.base.scenario.recovery.enabled;
  const bool recovery_depth = recovery && figure == "recovery_depth.png";
  const bool recovery_heading = recovery && figure == "recovery_heading.png";
  if (!sweep && !study && !recovery_depth && !recovery_heading) {
    return {PlotError::kUnknownFigure, nullptr};
  }
  if (!Succeeded(job)) return {PlotError::kNotFinished, nullptr};
  const render::RenderOptions options;
  return Cached(job, figure, files, [&] {
    const auto result = CampaignResultOf(job, threads, max_basis_record_bytes);
    std::vector<std::uint8_t> png;
    renderers.With([&](render::Renderer& r) {
      if (sweep) {
        png = r.RenderSweepPng(experiment::SweepFigure(*result), options);
      } else if (study) {
        png = r.RenderStudyPng(experiment::StudyFigure(*result), options);
      } else {
        png = r.RenderStudyPng(
            experiment::RecoveryFigure(
                {{"", result.get()}}, recovery_depth ? experiment::RecoveryQuantity::kDepthExcursion
                                                     : experiment::RecoveryQuantity::kHeadingError),
            options);
      }
    });
    return png;
  });
}

}  // namespace subfdc::server
