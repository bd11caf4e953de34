#include "server/app.h"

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

}  // namespace

App::App(ServerOptions o)
    : options(std::move(o)),
      store(options.max_retained_jobs, options.max_retained_bytes, Listener(&metrics)),
      pool(options.workers, options.max_queued_jobs),
      // One renderer per HTTP thread could be 16 GL contexts; two are plenty on two cores.
      renderers(2, options.render) {}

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
