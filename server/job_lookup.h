#pragma once
// Finding the job a route names and reading its status: shared by /v1/runs and /v1/campaigns.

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

/// Whether a job has reached a final state, read under its lock (a queued job that was cancelled).
inline bool LockedIsFinal(const Job& job) {
  std::lock_guard<std::mutex> lock(job.mutex);
  return IsFinal(job.state);
}

/// A job's status document, read under its lock.
inline nlohmann::json LockedStatus(const Job& job) {
  std::lock_guard<std::mutex> lock(job.mutex);
  return job.StatusJson();
}

}  // namespace subfdc::server
