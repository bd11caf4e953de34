#include "server/app.h"

#include <algorithm>

#include "server/log.h"

namespace subfdc::server {

namespace {

TransitionListener Listener(Metrics* metrics) {
  return [metrics](const Job& job, const std::string& from, const std::string& to) {
    metrics->JobTransition(job.kind, from, to);
    nlohmann::json fields = {{"id", job.id}, {"kind", job.kind}, {"from", from}, {"to", to}};
    if (to == "failed" || to == "cancelled") {
      std::lock_guard<std::mutex> lock(job.mutex);
      fields["error"] = job.error;
    }
    LogEvent("job", std::move(fields));
  };
}

std::unique_ptr<JobDatabase> OpenDatabase(const ServerOptions& o) {
  if (!o.persist) return nullptr;
  if (o.data_dir.empty()) throw StorageError("persist is on but no data directory is set");
  return std::make_unique<JobDatabase>(o.data_dir);
}

RetentionLimits Limits(const ServerOptions& o) {
  return {o.max_retained_jobs, o.max_retained_bytes, o.max_retained_age_s};
}

}  // namespace

App::App(ServerOptions o)
    : options(std::move(o)),
      basis_cache(options.basis_cache_bytes),
      database(OpenDatabase(options)),
      store(Limits(options), Listener(&metrics), database.get(),
            [this](const Job& job, const std::string& reason) {
              metrics.CountEviction(job.kind, reason);
            }),
      pool(options.workers, options.max_queued_jobs, options.worker_nice),
      // One renderer per HTTP thread could be 16 GL contexts; two are plenty on two cores.
      renderers(2, options.render) {
  if (options.warm_renderers) renderers.StartWarmUp();
  interrupted_jobs = store.Restore();
  metrics.CountInterrupted(interrupted_jobs);
  // Jobs age without anything happening to them: look a tenth of the age limit apart (at most a
  // minute), so one outlives the limit by at most a tenth.
  const auto period =
      std::chrono::duration<double>(std::clamp(options.max_retained_age_s / 10.0, 0.05, 60.0));
  janitor_ = std::thread([this, period] {
    std::unique_lock<std::mutex> lock(janitor_mutex_);
    while (!janitor_wake_.wait_for(lock, period, [this] { return janitor_stop_; })) {
      lock.unlock();
      store.Enforce();
      lock.lock();
    }
  });
}

App::~App() {
  {
    std::lock_guard<std::mutex> lock(janitor_mutex_);
    janitor_stop_ = true;
  }
  janitor_wake_.notify_all();
  janitor_.join();
}

void DrainJobs(App& app) {
  app.stopping = true;
  const auto grace =
      std::chrono::milliseconds(static_cast<long long>(app.options.shutdown_grace_s * 1000.0));
  LogEvent("stopping", {{"running_jobs", app.pool.running()},
                        {"queued_jobs", app.pool.queued()},
                        {"grace_s", app.options.shutdown_grace_s}});
  app.pool.Shutdown(grace, [&app] {
    LogEvent("cancelling", {{"running_jobs", app.pool.running()}});
    app.store.CancelAll();
  });
}

}  // namespace subfdc::server
