#pragma once
// Finding the job a route names and reading its status: shared by /v1/runs, /v1/campaigns,
// /v1/calibrations and /v1/evaluations.

#include <memory>
#include <mutex>
#include <string>

#include "server/app.h"
#include "server/http_util.h"
#include "server/jobs.h"
#include "server/request_params.h"

namespace subfdc::server {

/// The job of type T whose id is the route's first capture, or nullptr after answering 404
/// ("no <what> '<id>'"); an id that is not a safe path token is answered the same way.
template <typename T>
std::shared_ptr<T> FindJob(App& app, const httplib::Request& req, httplib::Response& res,
                           const char* what) {
  const std::string id = req.matches[1].str();
  auto job = IsSafePathToken(id) ? std::dynamic_pointer_cast<T>(app.store.Find(id)) : nullptr;
  if (!job) SendProblem(res, 404, std::string("no ") + what + " '" + id + "'", {}, 0, req.path);
  return job;
}

/// The calibration of the succeeded calibration job `id` that a request names at `pointer`
/// (POST /v1/evaluations, detector.calibration_id of a run), or nullptr after answering 404 (no
/// such calibration), 409 (not succeeded) or 500 (its stored model does not read back).
/// `judges` (optional) receives the calibration job's JudgeSlot.
std::shared_ptr<const experiment::Calibration> FindCalibration(
    App& app, const std::string& id, const std::string& pointer, const httplib::Request& req,
    httplib::Response& res, std::shared_ptr<JudgeSlot>* judges = nullptr);

/// FindCalibration for a request that runs `scenario` (at JSON pointer `scenario_pointer`) under
/// the calibration: also answers 422 and returns nullptr when the scenario differs from the
/// calibrated one apart from faults and noise seed (api::ScenarioHash).
std::shared_ptr<const experiment::Calibration> FindCalibrationFor(
    App& app, const std::string& id, const std::string& pointer, const sim::Scenario& scenario,
    const std::string& scenario_pointer, const httplib::Request& req, httplib::Response& res,
    std::shared_ptr<JudgeSlot>* judges = nullptr);

/// Whether a job has reached a final state, read under its lock (a queued job that was cancelled).
inline bool LockedIsFinal(const Job& job) {
  std::lock_guard<std::mutex> lock(job.mutex);
  return IsFinal(job.state);
}

/// A job's status document, serialized, read under its lock (a final job's is kept ready).
inline std::string LockedStatusText(const Job& job) {
  std::lock_guard<std::mutex> lock(job.mutex);
  return job.sealed_status.empty() ? DumpJson(job.StatusJson()) : job.sealed_status;
}

/// Answers `status` with the job's status document.
inline void SendStatus(httplib::Response& res, int status, const Job& job) {
  res.status = status;
  res.set_content(LockedStatusText(job), "application/json");
}

/// {"<key>": [status, ...]} of `jobs`, joined from the serialized documents.
inline void SendStatusList(httplib::Response& res, const std::string& key,
                           const std::vector<std::shared_ptr<Job>>& jobs) {
  std::string body = "{\"" + key + "\":[";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (i) body += ',';
    body += LockedStatusText(*jobs[i]);
  }
  body += "]}";
  res.status = 200;
  res.set_content(body, "application/json");
}

/// The routes every job collection has: POST `collection` (`create`), GET `collection` (the
/// statuses of the jobs of `kind`, newest first, under "<kind>s"), GET and DELETE
/// `collection`/{id} (404 "no <kind> '<id>'" for an id of no job of type T).
template <typename T>
void RegisterJobCollection(httplib::Server& server, App& app, const std::string& collection,
                           const std::string& kind,
                           void (*create)(const httplib::Request&, httplib::Response&, App&)) {
  server.Post(collection, [&app, create](const httplib::Request& req, httplib::Response& res) {
    create(req, res, app);
  });
  server.Get(collection, [&app, kind](const httplib::Request&, httplib::Response& res) {
    SendStatusList(res, kind + "s", app.store.List(kind));
  });
  const std::string item = collection + "/([^/]+)";
  server.Get(item, [&app, kind](const httplib::Request& req, httplib::Response& res) {
    if (auto job = FindJob<T>(app, req, res, kind.c_str())) SendStatus(res, 200, *job);
  });
  server.Delete(item, [&app, kind](const httplib::Request& req, httplib::Response& res) {
    if (auto job = FindJob<T>(app, req, res, kind.c_str())) DeleteJob(job, res, app);
  });
}

}  // namespace subfdc::server
