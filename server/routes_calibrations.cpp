// /v1/calibrations and /v1/evaluations: calibrations of the residual detectors on no-fault runs
// of a scenario and evaluations of a finished calibration on fresh seeds, as jobs; status,
// cancel/remove, a calibration's full model, an evaluation's runs (JSON or CSV).

#include "api/calibration_json.h"
#include "server/app.h"
#include "server/http_util.h"
#include "server/job_lookup.h"
#include "server/job_runner.h"
#include "server/job_submission.h"
#include "server/restored_results.h"

namespace subfdc::server {

std::shared_ptr<const experiment::Calibration> FindCalibration(App& app, const std::string& id,
                                                               const std::string& pointer,
                                                               const httplib::Request& req,
                                                               httplib::Response& res,
                                                               std::shared_ptr<JudgeSlot>* judges) {
  auto job =
      IsSafePathToken(id) ? std::dynamic_pointer_cast<CalibrationJob>(app.store.Find(id)) : nullptr;
  if (!job) {
    SendProblem(res, 404, "no calibration '" + id + "'",
                {{pointer, id, "must be the id of a calibration on this server"}}, 0, req.path);
    return nullptr;
  }
  std::shared_ptr<const experiment::Calibration> calibration;
  try {
    calibration = CalibrationOf(*job);
  } catch (const RegenerationError& e) {
    SendProblem(res, 500, e.what(), {}, 0, req.path);
    return nullptr;
  }
  if (!calibration) {
    std::string state;
    {
      std::lock_guard<std::mutex> lock(job->mutex);
      state = ToString(job->state);
    }
    SendProblem(res, 409, "calibration '" + id + "' is " + state + ", not succeeded",
                {{pointer, id, "must name a succeeded calibration"}}, 0, req.path);
  }
  if (calibration && judges) *judges = job->judges;
  return calibration;
}

std::shared_ptr<const experiment::Calibration> FindCalibrationFor(
    App& app, const std::string& id, const std::string& pointer, const sim::Scenario& scenario,
    const std::string& scenario_pointer, const httplib::Request& req, httplib::Response& res,
    std::shared_ptr<JudgeSlot>* judges) {
  auto calibration = FindCalibration(app, id, pointer, req, res, judges);
  if (!calibration) return nullptr;
  const std::string calibrated = api::ScenarioHash(calibration->scenario);
  const std::string requested = api::ScenarioHash(scenario);
  if (calibrated == requested) return calibration;
  SendProblem(res, 422,
              "the scenario differs from the one calibration '" + id +
                  "' was made for (apart from faults and noise seed)",
              {{scenario_pointer, requested,
                "must have the calibrated scenario's hash " + calibrated +
                    " (GET /v1/calibrations/" + id + " shows its scenario)"}},
              0, req.path);
  return nullptr;
}

namespace {

void CreateCalibration(const httplib::Request& req, httplib::Response& res, App& app) {
  if (RefusedWhileStopping(app, req, res)) return;
  const auto body = ReadJsonBody(req, res);
  if (!body) return;
  api::CalibrationRequest request;
  try {
    request = api::ParseCalibrationRequest(*body, app.options.max_calibration_runs);
    CheckRunDuration(app, request.scenario.maneuver.duration_s, "/scenario/maneuver/duration_s");
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  SubmitManyRunJob(
      app, req, res, "/v1/calibrations",
      [&] { return app.store.AddCalibration(std::move(request), body->dump()); },
      [&app](CalibrationJob& job, int threads, double max_wall_s, JobStore& store,
             Metrics& metrics) {
        ExecuteCalibration(job, threads, max_wall_s, app.options.calibration_memory_bytes, store,
                           metrics);
      });
}

void CreateEvaluation(const httplib::Request& req, httplib::Response& res, App& app) {
  if (RefusedWhileStopping(app, req, res)) return;
  const auto body = ReadJsonBody(req, res);
  if (!body) return;
  api::EvaluationRequest request;
  try {
    request = api::ParseEvaluationRequest(*body, true, app.options.max_calibration_runs);
  } catch (const api::RequestError& e) {
    SendRequestError(res, e, req.path);
    return;
  }
  auto calibration = FindCalibration(app, request.calibration_id, "/calibration_id", req, res);
  if (!calibration) return;
  // Evaluate refuses seeds that overlap the calibration's; said here, as a 422, not as a failed
  // job.
  const auto& c = calibration->settings;
  const std::uint64_t cal_end =
      c.first_seed + static_cast<std::uint64_t>(c.model_runs + c.threshold_runs);
  const auto& e = request.settings;
  const std::uint64_t eval_end = e.first_seed + static_cast<std::uint64_t>(e.seeds);
  if (e.first_seed < cal_end && c.first_seed < eval_end) {
    SendProblem(res, 422, "the evaluation seeds overlap the calibration's",
                {{"/evaluation/first_seed", e.first_seed,
                  "seeds [" + std::to_string(e.first_seed) + ", " + std::to_string(eval_end) +
                      ") must not overlap the calibration's [" + std::to_string(c.first_seed) +
                      ", " + std::to_string(cal_end) + ")"}},
                0, req.path);
    return;
  }
  SubmitManyRunJob(
      app, req, res, "/v1/evaluations",
      [&] {
        return app.store.AddEvaluation(std::move(request), std::move(calibration), body->dump());
      },
      ExecuteEvaluation);
}

// A sealed text document of a job, or 409 while it has none.
void SendSealed(httplib::Response& res, const httplib::Request& req, const std::string& text,
                const char* content_type, const std::string& what) {
  if (text.empty()) {
    SendProblem(res, 409, what + " exists once the job has succeeded", {}, 0, req.path);
    return;
  }
  res.status = 200;
  res.set_content(text, content_type);
}

}  // namespace

void RegisterCalibrationRoutes(httplib::Server& server, App& app) {
  RegisterJobCollection<CalibrationJob>(server, app, "/v1/calibrations", "calibration",
                                        CreateCalibration);
  server.Get(R"(/v1/calibrations/([^/]+)/model)",
             [&app](const httplib::Request& req, httplib::Response& res) {
               auto job = FindJob<CalibrationJob>(app, req, res, "calibration");
               if (!job) return;
               std::string model;
               {
                 std::lock_guard<std::mutex> lock(job->mutex);
                 model = job->model_json;
               }
               SendSealed(res, req, model, "application/json", "the model");
             });
  RegisterJobCollection<EvaluationJob>(server, app, "/v1/evaluations", "evaluation",
                                       CreateEvaluation);
  server.Get(R"(/v1/evaluations/([^/]+)/runs)",
             [&app](const httplib::Request& req, httplib::Response& res) {
               auto job = FindJob<EvaluationJob>(app, req, res, "evaluation");
               if (!job) return;
               const auto wants_csv = WantsCsv(req, res);
               if (!wants_csv) return;
               const bool csv = *wants_csv;
               std::string runs;
               {
                 std::lock_guard<std::mutex> lock(job->mutex);
                 runs = csv ? job->runs_csv : job->runs_json;
               }
               if (csv || runs.empty()) {
                 SendSealed(res, req, runs, "text/csv; charset=utf-8", "the runs table");
               } else {
                 // The sealed array as it is, not parsed and dumped again.
                 res.status = 200;
                 res.set_content("{\"runs\":" + runs + "}", "application/json");
               }
             });
}

}  // namespace subfdc::server
