// /v1/runs: create (201 + Location, queued on the worker pool), list, status, cancel/remove,
// block streams, samples and plots.

#include "api/calibration_json.h"
#include "api/results_json.h"
#include "api/run_request_json.h"
#include "render/render_error.h"
#include "server/app.h"
#include "server/artifacts.h"
#include "server/http_util.h"
#include "server/job_lookup.h"
#include "server/job_runner.h"
#include "server/job_submission.h"
#include "server/log.h"
#include "server/request_params.h"
#include "server/restored_results.h"

namespace subfdc::server {

namespace {

std::shared_ptr<RunJob> FindRun(App& app, const httplib::Request& req, httplib::Response& res) {
  return FindJob<RunJob>(app, req, res, "run");
}

void CreateRun(const httplib::Request& req, httplib::Response& res, App& app) {
  if (RefusedWhileStopping(app, req, res)) return;
  const auto body = ReadJsonBody(req, res);
  if (!body) return;
  experiment::RunRequest request;
  std::optional<std::string> calibration_id;
  try {
    nlohmann::json run_request = *body;
    std::vector<api::FieldProblem> problems;
    calibration_id = api::TakeCalibrationId(run_request, "", &problems);
    request = api::ParseRunRequest(run_request, "", &problems);
    if (!problems.empty()) throw api::RequestError(std::move(problems));
    CheckRunDuration(app, request.scenario.maneuver.duration_s, "/scenario/maneuver/duration_s");
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  std::shared_ptr<const experiment::Calibration> calibration;
  std::shared_ptr<JudgeSlot> judges;
  if (calibration_id) {
    calibration = FindCalibrationFor(app, *calibration_id, "/detector/calibration_id",
                                     request.scenario, "/scenario", req, res, &judges);
    if (!calibration) return;
  }
  std::shared_ptr<RunJob> job;
  try {
    job = app.store.AddRun(std::move(request), body->dump());
  } catch (const StorageError& e) {
    RefuseUnstored(e, req, res);
    return;
  }
  if (calibration_id) {
    std::lock_guard<std::mutex> lock(job->mutex);
    job->calibration_id = *calibration_id;
    job->calibration = std::move(calibration);
    job->judges = std::move(judges);
    job->request_json["detector"]["calibration_id"] = *calibration_id;
  }
  QueueJob(
      app, job,
      [job, &app] {
        ExecuteRun(*job, app.options.max_job_wall_s, app.basis_cache, app.store, app.metrics);
      },
      "/v1/runs", req, res);
}

}  // namespace

void DeleteJob(const std::shared_ptr<Job>& job, httplib::Response& res, App& app) {
  bool active = false;
  {
    std::lock_guard<std::mutex> lock(job->mutex);
    active = !IsFinal(job->state);
    if (active) job->cancel = true;
  }
  job->changed.notify_all();
  if (active) {
    // Waiting jobs end now; running ones stop at their next sample.
    app.store.TransitionFrom(*job, JobState::kQueued, JobState::kCancelled,
                             "cancelled before it started");
    SendStatus(res, 202, *job);
  } else {
    app.store.Remove(job->id);
    res.status = 204;
  }
}

namespace {

void Samples(const httplib::Request& req, httplib::Response& res, RunJob& job) {
  const auto wants_csv = WantsCsv(req, res);
  if (!wants_csv) return;
  const bool csv = *wants_csv;
  std::shared_ptr<const experiment::RunResult> result;
  try {
    result = RunResultOf(job);
  } catch (const RegenerationError& e) {
    SendProblem(res, 500, e.what(), {}, 0, req.path);
    return;
  }
  if (!result) {
    SendProblem(res, 409, "the run has not succeeded (yet); samples exist once it has", {}, 0,
                req.path);
    return;
  }
  if (csv) {
    res.set_content(api::SamplesToCsv(result->samples), "text/csv; charset=utf-8");
  } else {
    SendJson(res, 200, api::SamplesToJson(result->samples));
  }
}

}  // namespace

void ServePlot(const httplib::Request& req, httplib::Response& res, App& app,
               const std::function<PlotResult()>& make) {
  try {
    const PlotResult plot = make();
    if (plot.error == PlotError::kUnknownFigure) {
      SendProblem(res, 404, "no figure '" + std::string(req.matches[2]) + "' for this job", {}, 0,
                  req.path);
    } else if (plot.error == PlotError::kNotFinished) {
      SendProblem(res, 409, "the job has not succeeded (yet); its plots exist once it has", {}, 0,
                  req.path);
    } else {
      app.store.Enforce();  // the cached PNG counts towards the retained memory
      res.set_content(reinterpret_cast<const char*>(plot.png->data()), plot.png->size(),
                      "image/png");
    }
  } catch (const RenderingUnavailable& e) {
    // The pool logged the failed attempt; Retry-After is when it will try again.
    SendProblem(res, 503, std::string("plots cannot be rendered now: ") + e.what(), {},
                e.retry_after_s(), req.path);
  } catch (const render::ContextError& e) {
    SendProblem(res, 503, std::string("plots cannot be rendered now: ") + e.what(), {},
                kRetryAfterS, req.path);
  } catch (const RegenerationError& e) {
    SendProblem(res, 500, e.what(), {}, 0, req.path);
  } catch (const render::RenderError& e) {
    // A figure that fails mid-way (e.g. a GL error): a fault of ours, not of the request. The
    // renderer went back to the pool, so the job's other plots and later requests still work.
    LogEvent("plot_failed", {{"path", req.path}, {"error", e.what()}});
    SendProblem(res, 500, std::string("the figure could not be drawn: ") + e.what(), {}, 0,
                req.path);
  }
}

void RegisterRunRoutes(httplib::Server& server, App& app) {
  server.Post("/v1/runs", [&app](const httplib::Request& req, httplib::Response& res) {
    CreateRun(req, res, app);
  });
  server.Get("/v1/runs", [&app](const httplib::Request&, httplib::Response& res) {
    SendStatusList(res, "runs", app.store.List("run"));
  });
  server.Get(R"(/v1/runs/([^/]+))", [&app](const httplib::Request& req, httplib::Response& res) {
    if (auto job = FindRun(app, req, res)) SendStatus(res, 200, *job);
  });
  server.Delete(R"(/v1/runs/([^/]+))", [&app](const httplib::Request& req, httplib::Response& res) {
    if (auto job = FindRun(app, req, res)) DeleteJob(job, res, app);
  });
  server.Get(R"(/v1/runs/([^/]+)/blocks)",
             [&app](const httplib::Request& req, httplib::Response& res) {
               if (auto job = FindRun(app, req, res)) ServeBlockStream(req, res, job, app);
             });
  server.Get(R"(/v1/runs/([^/]+)/samples)",
             [&app](const httplib::Request& req, httplib::Response& res) {
               if (auto job = FindRun(app, req, res)) Samples(req, res, *job);
             });
  server.Get(R"(/v1/runs/([^/]+)/plots/([^/]+))",
             [&app](const httplib::Request& req, httplib::Response& res) {
               if (auto job = FindRun(app, req, res)) {
                 ServePlot(req, res, app, [&] {
                   return RunPlot(*job, req.matches[2], app.renderers, app.store.database());
                 });
               }
             });
}

}  // namespace subfdc::server
