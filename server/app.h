#pragma once
// Everything the routes share: options and limits, metrics, the job store, the worker pool, the
// renderers, and the stop flag. One App per process; its parts are thread-safe.

// Eigen before httplib: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen headers
// included after it.
// clang-format off
#include <Eigen/Dense>
#include <httplib.h>
// clang-format on

#include <atomic>
#include <condition_variable>
#include <memory>
#include <thread>

#include "experiment/basis_cache.h"
#include "server/artifacts.h"
#include "server/jobs.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/renderer_pool.h"
#include "server/worker_pool.h"

namespace subfdc::server {

/// Seconds a client should wait before retrying a request refused for load.
inline constexpr int kRetryAfterS = 5;

struct App {
  /// Opens the data directory's database (StorageError when it cannot) unless persist is off,
  /// restores its jobs, and starts the thread that applies the age limit.
  explicit App(ServerOptions options);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  ServerOptions options;
  /// Basis runs recorded by earlier runs, which later runs of the same scenario read.
  experiment::BasisCache basis_cache;
  Metrics metrics;
  std::unique_ptr<JobDatabase> database;  ///< Null with persist off.
  JobStore store;
  WorkerPool pool;
  RendererPool renderers;
  std::atomic<bool> stopping{false};
  std::atomic<std::size_t> open_streams{0};
  int interrupted_jobs = 0;  ///< Found queued or running at start (now failed).

 private:
  std::mutex janitor_mutex_;
  std::condition_variable janitor_wake_;
  bool janitor_stop_ = false;
  std::thread janitor_;  // last: started once everything above exists
};

/// Registers every route of the API (routes_*.cpp) and the shared handlers (CORS, errors, 405,
/// logging, metrics) on `server`.
void RegisterRoutes(httplib::Server& server, App& app);
void RegisterServiceRoutes(httplib::Server& server, App& app);
void RegisterRunRoutes(httplib::Server& server, App& app);
void RegisterCampaignRoutes(httplib::Server& server, App& app);
void RegisterCalibrationRoutes(httplib::Server& server, App& app);

/// The block stream of a run (NDJSON, or SSE when asked for), or 429 when max_streams are open.
void ServeBlockStream(const httplib::Request& req, httplib::Response& res,
                      std::shared_ptr<RunJob> job, App& app);

/// Answers a plot request: the PNG, 404 for a figure the job does not have, 409 before it
/// succeeded, 503 without a GL context.
void ServePlot(const httplib::Request& req, httplib::Response& res, App& app,
               const std::function<PlotResult()>& make);

/// DELETE of a job: an active one is cancelled (202; a queued one at once), a finished one is
/// removed (204).
void DeleteJob(const std::shared_ptr<Job>& job, httplib::Response& res, App& app);

/// The stop sequence after SIGTERM: refuse new work, drop queued jobs, let running ones finish
/// within the grace time and then cancel them (streams end with the final state).
void DrainJobs(App& app);

}  // namespace subfdc::server
