// /v1/campaigns: sweeps, parameter studies and noise studies as jobs; status, cancel/remove,
// per-run records (JSON or CSV), the summary and the plot.

#include "api/calibration_json.h"
#include "api/campaign_json.h"
#include "api/results_json.h"
#include "server/app.h"
#include "server/artifacts.h"
#include "server/http_util.h"
#include "server/job_lookup.h"
#include "server/job_runner.h"
#include "server/job_submission.h"
#include "server/request_params.h"

namespace subfdc::server {

namespace {

std::shared_ptr<CampaignJob> FindCampaign(App& app, const httplib::Request& req,
                                          httplib::Response& res) {
  return FindJob<CampaignJob>(app, req, res, "campaign");
}

void CreateCampaign(const httplib::Request& req, httplib::Response& res, App& app) {
  if (RefusedWhileStopping(app, req, res)) return;
  const auto body = ReadJsonBody(req, res);
  if (!body) return;
  api::CampaignSpec spec;
  std::vector<experiment::PlannedRun> plan;
  std::optional<std::string> calibration_id;
  try {
    nlohmann::json doc = *body;
    std::vector<api::FieldProblem> problems;
    if (doc.is_object() && doc.contains("base")) {
      calibration_id = api::TakeCalibrationId(doc["base"], "/base", &problems);
    }
    if (!problems.empty()) throw api::RequestError(std::move(problems));
    spec = api::ParseCampaignSpec(doc, app.options.max_campaign_runs);
    if (calibration_id && spec.base.scenario.recovery.enabled) {
      // The calibrated methods judge the real vehicle as calibrated, without the switch.
      throw api::RequestError({{"/base/scenario/recovery/enabled", true,
                                "a campaign judged by a calibration does not apply recovery"}});
    }
    CheckRunDuration(app, spec.base.scenario.maneuver.duration_s,
                     "/base/scenario/maneuver/duration_s");
    plan = api::PlanCampaign(spec, app.options.max_campaign_runs);
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  std::shared_ptr<const experiment::Calibration> calibration;
  if (calibration_id) {
    calibration = FindCalibrationFor(app, *calibration_id, "/base/detector/calibration_id",
                                     spec.base.scenario, "/base/scenario", req, res);
    if (!calibration) return;
  }
  SubmitManyRunJob(
      app, req, res, "/v1/campaigns",
      [&] {
        auto job = app.store.AddCampaign(std::move(spec), std::move(plan), body->dump());
        if (calibration_id) {
          std::lock_guard<std::mutex> lock(job->mutex);
          job->SetCalibrationId(*calibration_id);
          job->calibration = std::move(calibration);
        }
        return job;
      },
      [&app](CampaignJob& job, int threads, double max_wall_s, JobStore& store, Metrics& metrics) {
        // A campaign's own record is bounded as one of the runs' cache's records is (a quarter of
        // its budget), beside that cache.
        ExecuteCampaign(job, threads, max_wall_s, app.options.basis_cache_bytes / 4, store,
                        metrics);
      });
}

}  // namespace

void RegisterCampaignRoutes(httplib::Server& server, App& app) {
  RegisterJobCollection<CampaignJob>(server, app, "/v1/campaigns", "campaign", CreateCampaign);
  server.Get(R"(/v1/campaigns/([^/]+)/records)", [&app](const httplib::Request& req,
                                                        httplib::Response& res) {
    auto job = FindCampaign(app, req, res);
    if (!job) return;
    const auto wants_csv = WantsCsv(req, res);
    if (!wants_csv) return;
    const bool csv = *wants_csv;
    bool partial = true;  // cancelled, or failed over max_job_wall_s: the runs done so far
    bool has_records = false;
    std::string records, residual;
    {
      std::lock_guard<std::mutex> lock(job->mutex);
      partial = job->state != JobState::kSucceeded;
      has_records = job->has_records;
      if (has_records) records = csv ? job->records_csv : job->records_json;
      if (!csv) residual = job->residual_records_json;
    }
    if (!has_records) {
      SendProblem(res, 409, "the campaign has not finished; records exist once it has", {}, 0,
                  req.path);
      return;
    }
    if (csv) {
      res.set_header("X-Subfdc-Partial", partial ? "true" : "false");
      res.set_content(records, "text/csv; charset=utf-8");
    } else {
      // The sealed arrays as they are, not parsed and dumped again (a 2,500-run campaign is
      // ~1 MB).
      res.status = 200;
      res.set_content("{\"runs\":" + records +
                          (residual.empty() ? "" : ",\"residual_detection\":" + residual) +
                          ",\"partial\":" + (partial ? "true" : "false") + "}",
                      "application/json");
    }
  });
  server.Get(R"(/v1/campaigns/([^/]+)/summary)",
             [&app](const httplib::Request& req, httplib::Response& res) {
               auto job = FindCampaign(app, req, res);
               if (!job) return;
               nlohmann::json summary;
               {
                 std::lock_guard<std::mutex> lock(job->mutex);
                 summary = job->summary_json;
               }
               if (summary.is_null()) {
                 SendProblem(res, 409, "the campaign has not succeeded (yet)", {}, 0, req.path);
                 return;
               }
               SendJson(res, 200, summary);
             });
  server.Get(R"(/v1/campaigns/([^/]+)/plots/([^/]+))", [&app](const httplib::Request& req,
                                                              httplib::Response& res) {
    if (auto job = FindCampaign(app, req, res)) {
      ServePlot(req, res, app, [&] {
        return CampaignPlot(*job, req.matches[2], app.renderers, app.store.database(),
                            app.options.campaign_threads, app.options.basis_cache_bytes / 4);
      });
    }
  });
}

}  // namespace subfdc::server
