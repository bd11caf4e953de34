// /v1/campaigns: sweeps, parameter studies and noise studies as jobs; status, cancel/remove,
// per-run records (JSON or CSV), the summary and the plot.

#include "api/campaign_json.h"
#include "api/results_json.h"
#include "server/app.h"
#include "server/artifacts.h"
#include "server/http_util.h"
#include "server/job_lookup.h"
#include "server/job_runner.h"
#include "server/request_params.h"

namespace subfdc::server {

namespace {

std::shared_ptr<CampaignJob> FindCampaign(App& app, const httplib::Request& req,
                                          httplib::Response& res) {
  return FindJob<CampaignJob>(app, req, res, "campaign");
}

void CreateCampaign(const httplib::Request& req, httplib::Response& res, App& app) {
  if (app.stopping) {
    SendProblem(res, 503, "the server is stopping", {}, kRetryAfterS, req.path);
    return;
  }
  const auto body = ReadJsonBody(req, res);
  if (!body) return;
  api::CampaignSpec spec;
  std::vector<experiment::PlannedRun> plan;
  try {
    spec = api::ParseCampaignSpec(*body, app.options.max_campaign_runs);
    if (spec.base.scenario.maneuver.duration_s > app.options.max_run_duration_s) {
      throw api::RequestError(
          {{"/base/scenario/maneuver/duration_s", spec.base.scenario.maneuver.duration_s,
            "must be at most max_run_duration_s = " +
                api::FormatNumber(app.options.max_run_duration_s) + " on this server"}});
    }
    plan = api::PlanCampaign(spec, app.options.max_campaign_runs);
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  auto job = app.store.AddCampaign(std::move(spec), std::move(plan));
  const int threads = app.options.campaign_threads;
  const bool queued = app.pool.TrySubmit(
      {[job, threads, &app] {
         ExecuteCampaign(*job, threads, app.options.max_job_wall_s, app.store, app.metrics);
       },
       [job, &app] {
         app.store.TransitionFrom(*job, JobState::kQueued, JobState::kCancelled,
                                  "the server stopped");
       }},
      [job] { return LockedIsFinal(*job); });
  if (!queued) {
    app.store.Discard(job->id);
    SendProblem(res, 429,
                "the job queue is full (max_queued_jobs = " +
                    std::to_string(app.options.max_queued_jobs) + "); retry later",
                {}, kRetryAfterS, req.path);
    return;
  }
  res.set_header("Location", "/v1/campaigns/" + job->id);
  SendJson(res, 201, LockedStatus(*job));
}

std::shared_ptr<const experiment::CampaignResult> ResultOf(CampaignJob& job, bool succeeded_only) {
  std::lock_guard<std::mutex> lock(job.mutex);
  if (succeeded_only && job.state != JobState::kSucceeded) return nullptr;
  return job.result;
}

}  // namespace

void RegisterCampaignRoutes(httplib::Server& server, App& app) {
  server.Post("/v1/campaigns", [&app](const httplib::Request& req, httplib::Response& res) {
    CreateCampaign(req, res, app);
  });
  server.Get("/v1/campaigns", [&app](const httplib::Request&, httplib::Response& res) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& job : app.store.List("campaign")) list.push_back(LockedStatus(*job));
    SendJson(res, 200, {{"campaigns", list}});
  });
  server.Get(R"(/v1/campaigns/([^/]+))",
             [&app](const httplib::Request& req, httplib::Response& res) {
               if (auto job = FindCampaign(app, req, res)) SendJson(res, 200, LockedStatus(*job));
             });
  server.Delete(R"(/v1/campaigns/([^/]+))",
                [&app](const httplib::Request& req, httplib::Response& res) {
                  if (auto job = FindCampaign(app, req, res)) DeleteJob(job, res, app);
                });
  server.Get(R"(/v1/campaigns/([^/]+)/records)", [&app](const httplib::Request& req,
                                                        httplib::Response& res) {
    auto job = FindCampaign(app, req, res);
    if (!job) return;
    bool bad = false;
    const bool csv = WantsCsv(req, &bad);
    if (bad) {
      SendProblem(res, 422, "format must be json or csv",
                  {{"/format", req.get_param_value("format"), "must be one of json, csv"}}, 0,
                  req.path);
      return;
    }
    const auto result = ResultOf(*job, false);
    bool partial = true;  // cancelled, or failed over max_job_wall_s: the runs done so far
    {
      std::lock_guard<std::mutex> lock(job->mutex);
      partial = job->state != JobState::kSucceeded;
    }
    if (!result) {
      SendProblem(res, 409, "the campaign has not finished; records exist once it has", {}, 0,
                  req.path);
      return;
    }
    if (csv) {
      res.set_header("X-Subfdc-Partial", partial ? "true" : "false");
      res.set_content(api::CampaignRunsToCsv(result->runs), "text/csv; charset=utf-8");
    } else {
      nlohmann::json runs = nlohmann::json::array();
      for (const auto& r : result->runs) runs.push_back(api::CampaignRunToJson(r));
      SendJson(res, 200, {{"runs", runs}, {"partial", partial}});
    }
  });
  server.Get(R"(/v1/campaigns/([^/]+)/summary)",
             [&app](const httplib::Request& req, httplib::Response& res) {
               auto job = FindCampaign(app, req, res);
               if (!job) return;
               const auto result = ResultOf(*job, true);
               if (!result) {
                 SendProblem(res, 409, "the campaign has not succeeded (yet)", {}, 0, req.path);
                 return;
               }
               SendJson(res, 200, api::CampaignSummaryToJson(result->summary));
             });
  server.Get(R"(/v1/campaigns/([^/]+)/plots/([^/]+))", [&app](const httplib::Request& req,
                                                              httplib::Response& res) {
    if (auto job = FindCampaign(app, req, res)) {
      ServePlot(req, res, app, [&] { return CampaignPlot(*job, req.matches[2], app.renderers); });
    }
  });
}

}  // namespace subfdc::server
