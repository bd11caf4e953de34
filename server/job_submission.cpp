#include "server/job_submission.h"

#include "api/results_json.h"
#include "server/http_util.h"
#include "server/job_lookup.h"
#include "server/log.h"

namespace subfdc::server {

void CheckRunDuration(const App& app, double duration_s, const std::string& pointer) {
  if (duration_s > app.options.max_run_duration_s) {
    throw api::RequestError(
        {{pointer, duration_s,
          "must be at most max_run_duration_s = " +
              api::FormatNumber(app.options.max_run_duration_s) + " on this server"}});
  }
}

bool RefusedWhileStopping(App& app, const httplib::Request& req, httplib::Response& res) {
  if (!app.stopping) return false;
  SendProblem(res, 503, "the server is stopping", {}, kRetryAfterS, req.path);
  return true;
}

void RefuseUnstored(const StorageError& e, const httplib::Request& req, httplib::Response& res) {
  LogEvent("storage_error", {{"what", e.what()}});
  SendProblem(res, 503, "the job could not be stored, so it was not accepted; retry later", {},
              kRetryAfterS, req.path);
}

void QueueJob(App& app, const std::shared_ptr<Job>& job, std::function<void()> work,
              const std::string& collection, const httplib::Request& req, httplib::Response& res) {
  // A waiting job already final (cancelled by DELETE) gives its queue place back.
  const bool queued =
      app.pool.TrySubmit({std::move(work),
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
  app.metrics.SetQueueLength(static_cast<double>(app.pool.queued()));
  res.set_header("Location", collection + "/" + job->id);
  SendStatus(res, 201, *job);
}

}  // namespace subfdc::server
