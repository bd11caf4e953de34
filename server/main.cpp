// subfdc-server: the HTTP/JSON API of subfdc (see docs/api.md and GET /openapi.json).
// SIGTERM/SIGINT: stop accepting work, let running jobs finish within --shutdown-grace-s, cancel
// the rest, close the listener, exit 0. --healthcheck probes a running server (for containers).

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "server/app.h"  // includes httplib.h after Eigen
#include "server/connection_front.h"
#include "server/log.h"

namespace {

using subfdc::server::LogEvent;
using subfdc::server::ServerOptions;

int HealthCheck(const ServerOptions& o) {
  const std::string host = o.host == "0.0.0.0" || o.host == "::" ? "127.0.0.1" : o.host;
  httplib::Client client(host, o.port);
  client.set_connection_timeout(2, 0);
  client.set_read_timeout(3, 0);
  const auto res = client.Get("/healthz");
  if (res && res->status == 200) return 0;
  std::cerr << "subfdc-server --healthcheck: no healthy answer from " << host << ":" << o.port
            << "\n";
  return 1;
}

// The Mesa shader cache wants a writable folder (render/README.md,
// docs/design-notes.md#osmesa); the default may not be one in a container.
void PrepareDataDir(ServerOptions& o) {
  if (o.data_dir.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    o.data_dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/subfdc-server";
  }
  const std::filesystem::path cache = std::filesystem::path(o.data_dir) / "mesa-shader-cache";
  std::error_code ec;
  std::filesystem::create_directories(cache, ec);
  if (ec) {
    LogEvent("warning", {{"what", "cannot create " + cache.string() + ": " + ec.message()}});
    return;
  }
  setenv("MESA_SHADER_CACHE_DIR", cache.c_str(), 0);
}

// Each connection is a file descriptor: raise the soft limit to what max_connections needs (up
// to the hard limit), or lower max_connections to what the limit allows.
std::size_t FitFileLimit(std::size_t max_connections) {
  constexpr rlim_t kReserve = 256;  // database, artifacts, renderers, listener, epoll
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return max_connections;
  const rlim_t want = static_cast<rlim_t>(max_connections) + kReserve;
  if (limit.rlim_cur < want) {
    const rlim_t before = limit.rlim_cur;
    limit.rlim_cur = limit.rlim_max == RLIM_INFINITY ? want : std::min(want, limit.rlim_max);
    if (setrlimit(RLIMIT_NOFILE, &limit) != 0) limit.rlim_cur = before;
    LogEvent("file_limit", {{"from", before}, {"to", limit.rlim_cur}});
  }
  if (limit.rlim_cur >= want) return max_connections;
  const std::size_t fit = limit.rlim_cur > kReserve + 1 ? limit.rlim_cur - kReserve : 1;
  LogEvent("warning", {{"what", "the file descriptor limit " + std::to_string(limit.rlim_cur) +
                                    " lowers max_connections to " + std::to_string(fit)}});
  return fit;
}

}  // namespace

int main(int argc, char** argv) {
  ServerOptions options;
  try {
    options = subfdc::server::ParseOptions(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::invalid_argument& e) {
    std::cerr << "subfdc-server: " << e.what() << "\n(see subfdc-server --help)\n";
    return 2;
  }
  if (options.help) {
    std::cout << subfdc::server::Usage();
    return 0;
  }
  if (options.healthcheck) return HealthCheck(options);
  PrepareDataDir(options);

  // Every thread created from here on inherits the blocked signals; only sigwait sees them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::unique_ptr<subfdc::server::App> owned_app;
  try {
    owned_app = std::make_unique<subfdc::server::App>(options);
  } catch (const subfdc::server::StorageError& e) {
    LogEvent("error", {{"what", e.what()}});
    return 1;
  }
  subfdc::server::App& app = *owned_app;
  LogEvent("restored", {{"data_dir", options.data_dir},
                        {"persist", options.persist},
                        {"jobs", app.store.List("run").size() + app.store.List("campaign").size()},
                        {"interrupted", app.interrupted_jobs}});
  subfdc::server::HostedServer server;
  // Keep-Alive headers name these; the connection front applies them.
  subfdc::server::FrontLimits limits;
  server.set_keep_alive_max_count(limits.max_requests_per_connection);
  server.set_keep_alive_timeout(
      std::max<time_t>(1, static_cast<time_t>(std::lround(options.keep_alive_timeout_s))));
  subfdc::server::RegisterRoutes(server, app);
  limits.connection = {options.header_timeout_s,     options.min_body_rate_bytes_s,
                       options.read_timeout_s,       options.write_timeout_s,
                       options.keep_alive_timeout_s, options.max_body_bytes};
  limits.max_connections = FitFileLimit(options.max_connections);
  limits.max_connections_per_client = options.max_connections_per_client;
  limits.worker_threads = options.http_threads;
  subfdc::server::ConnectionFront front(server, limits, app.metrics);
  if (!front.Listen(options.host, options.port)) {
    LogEvent("error", {{"what", "cannot listen on " + options.host + ":" +
                                    std::to_string(options.port) + ": " + std::strerror(errno)}});
    return 1;
  }
  std::thread listener([&front] { front.Run(); });
  LogEvent("listening", {{"host", options.host},
                         {"port", options.port},
                         {"workers", options.workers},
                         {"http_threads", options.http_threads},
                         {"max_streams", options.max_streams},
                         {"max_queued_jobs", options.max_queued_jobs},
                         {"max_body_bytes", options.max_body_bytes},
                         {"max_run_duration_s", options.max_run_duration_s},
                         {"max_campaign_runs", options.max_campaign_runs},
                         {"max_retained_jobs", options.max_retained_jobs},
                         {"max_retained_bytes", options.max_retained_bytes},
                         {"max_retained_age_s", options.max_retained_age_s},
                         {"token", !options.access.token.empty()},  // whether, never which
                         {"protect_reads", options.access.protect_reads},
                         {"cors_origins", options.access.cors_origins},
                         {"read_timeout_s", options.read_timeout_s},
                         {"header_timeout_s", options.header_timeout_s},
                         {"min_body_rate_bytes_s", options.min_body_rate_bytes_s},
                         {"max_connections", limits.max_connections},
                         {"max_connections_per_client", options.max_connections_per_client},
                         {"write_timeout_s", options.write_timeout_s}});

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  LogEvent("signal", {{"signal", signal_number == SIGTERM ? "SIGTERM" : "SIGINT"}});
  subfdc::server::DrainJobs(app);  // streams see the final states and end
  front.Stop();
  listener.join();
  LogEvent("stopped", nlohmann::json::object());
  return 0;
}
