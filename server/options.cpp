#include "server/options.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "flags/option_table.h"

namespace subfdc::server {

namespace {

using flags::Reject;

// The token file's content, without the trailing newline editors add. The message names the
// file, never what it holds.
std::string ReadTokenFile(const std::string& flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Reject(flag, path, "must be a readable file");
  std::ostringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
  if (token.empty()) Reject(flag, path, "must hold a non-empty token");
  for (const char c : token) {
    if (c <= ' ' || c == 0x7f) Reject(flag, path, "the token must be printable without spaces");
  }
  return token;
}

using Table = flags::OptionTable<ServerOptions>;

const Table& Options() {
  static const Table table =
      Table()
          .Text("host", &ServerOptions::host, "H", "address to listen on")
          .Integer("port", &ServerOptions::port, 1, 65535, "TCP port")
          .Integer("workers", &ServerOptions::workers, 1, 256, "simulation worker threads")
          .Integer("worker-nice", &ServerOptions::worker_nice, 0, 19,
                   "nice increment of the simulation threads; 0 = same as HTTP")
          .Integer("campaign-threads", &ServerOptions::campaign_threads, 1, 256,
                   "threads of one running campaign")
          .Integer("http-threads", &ServerOptions::http_threads, 0, 1024,
                   "threads answering requests; 0 = max-streams + 8")
          .Integer("max-body-bytes", &ServerOptions::max_body_bytes, 1024, 1LL << 32,
                   "largest request body; larger gets 413")
          .Number("max-run-duration-s", &ServerOptions::max_run_duration_s, 1.0, 20000.0,
                  "longest simulated run, s")
          .Integer("basis-cache-bytes", &ServerOptions::basis_cache_bytes, 0, 1LL << 40,
                   "memory of recorded basis runs that later runs of their scenario read; 0 = "
                   "none")
          .Integer("max-campaign-runs", &ServerOptions::max_campaign_runs, 1, 100000,
                   "most runs in one campaign")
          .Integer("max-calibration-runs", &ServerOptions::max_calibration_runs, 20, 100000,
                   "most runs in one calibration or evaluation")
          .Integer("calibration-memory-bytes", &ServerOptions::calibration_memory_bytes, 0,
                   1LL << 40,
                   "memory of one calibration's model-run residuals, read back instead of "
                   "simulating those runs again; 0 = none")
          .Integer("max-queued-jobs", &ServerOptions::max_queued_jobs, 0, 100000,
                   "jobs waiting for a worker; more gets 429")
          .Integer("max-retained-jobs", &ServerOptions::max_retained_jobs, 1, 1000000,
                   "finished jobs kept, oldest removed first")
          .Integer("max-retained-bytes", &ServerOptions::max_retained_bytes, 1 << 20, 1LL << 40,
                   "estimated memory of finished jobs kept")
          .Number("max-retained-age-s", &ServerOptions::max_retained_age_s, 0.1, 1e9,
                  "finished jobs older than this are removed, s")
          .Integer("max-streams", &ServerOptions::max_streams, 1, 1000,
                   "open block streams; more gets 429")
          .Number("max-job-wall-s", &ServerOptions::max_job_wall_s, 0.1, 86400.0,
                  "wall time a run or campaign may take; then it fails, s")
          .Number("shutdown-grace-s", &ServerOptions::shutdown_grace_s, 0.0, 3600.0,
                  "on SIGTERM, how long running jobs may finish, s")
          .Number("monitor-timeout-s", &ServerOptions::monitor_timeout_s, 0.1, 3600.0,
                  "longest /v1/monitor computation, s")
          .OnOff("render", &ServerOptions::render, "off answers plot requests with 503")
          .OnOff("warm-renderers", &ServerOptions::warm_renderers,
                 "on draws every figure once per renderer at start-up")
          .Custom("token-file", "FILE",
                  "file holding the bearer token POST/DELETE need (or SUBFDC_TOKEN); none by "
                  "default",
                  [](ServerOptions& o, const std::string& flag, const std::string& v) {
                    o.access.token = ReadTokenFile(flag, v);
                  })
          .Custom("protect-reads", "", "GET endpoints (but /healthz, /readyz) need the token too",
                  [](ServerOptions& o, const std::string&, const std::string&) {
                    o.access.protect_reads = true;
                  })
          .Custom("cors-origin", "ORIGIN",
                  "allowed CORS origin, repeatable; * = any; none given: * without a token, "
                  "none with one",
                  [](ServerOptions& o, const std::string& flag, const std::string& v) {
                    if (v.empty()) Reject(flag, v, "must not be empty");
                    o.access.cors_origins.push_back(v);
                    o.cors_configured = true;
                  })
          .Number("read-timeout-s", &ServerOptions::read_timeout_s, 0.05, 3600.0,
                  "longest wait for one read of a request body, s")
          .Number("write-timeout-s", &ServerOptions::write_timeout_s, 0.05, 3600.0,
                  "longest wait for a client to take response bytes, s")
          .Number("keep-alive-timeout-s", &ServerOptions::keep_alive_timeout_s, 0.05, 3600.0,
                  "idle time of a kept-alive connection, s")
          .Number("header-timeout-s", &ServerOptions::header_timeout_s, 0.05, 3600.0,
                  "request line and headers must arrive whole within this, else 408, s")
          .Number("min-body-rate-bytes-s", &ServerOptions::min_body_rate_bytes_s, 1.0, 1e12,
                  "slowest average body rate after header-timeout-s of grace, else 408, B/s")
          .Integer("max-connections", &ServerOptions::max_connections, 1, 1000000,
                   "open client connections; beyond, a waiting one is dropped")
          .Integer("max-connections-per-client", &ServerOptions::max_connections_per_client, 1,
                   1000000, "open connections per client address")
          .Text("data-dir", &ServerOptions::data_dir, "DIR",
                "jobs database, plot files, shader cache; unset: $TMPDIR/subfdc-server")
          .OnOff("persist", &ServerOptions::persist, "off keeps jobs in memory only, lost at exit")
          .Switch("healthcheck", &ServerOptions::healthcheck,
                  "probe a running server's /healthz and exit");
  return table;
}

std::string EnvName(const std::string& option) {
  std::string env = "SUBFDC_";
  for (const char c : option) env += c == '-' ? '_' : static_cast<char>(std::toupper(c));
  return env;
}

}  // namespace

ServerOptions ParseOptions(const std::vector<std::string>& args) {
  ServerOptions o;
  if (const char* token = std::getenv("SUBFDC_TOKEN"); token && *token) {
    o.access.token = token;  // --token-file or SUBFDC_TOKEN_FILE, read below, wins
  }
  // Options with a value only: a switch (--protect-reads, --healthcheck) is never ambient.
  for (const auto& option : Options().options()) {
    if (option.value_name.empty()) continue;
    if (const char* value = std::getenv(EnvName(option.name).c_str())) {
      try {
        option.set(o, "--" + option.name, value);
      } catch (const flags::UsageError& e) {
        throw flags::UsageError(EnvName(option.name) + " (environment): " + e.what());
      }
    }
  }
  flags::FlagReader reader(args);
  while (reader.Next()) {
    if (reader.flag() == "--help" || reader.flag() == "-h") {
      reader.NoValue();
      o.help = true;
    } else if (!Options().Apply(reader, o)) {
      reader.Unknown();
    }
  }
  if (o.access.protect_reads && o.access.token.empty()) {
    throw flags::UsageError("--protect-reads needs a token (--token-file or SUBFDC_TOKEN)");
  }
  if (!o.cors_configured && o.access.token.empty()) o.access.cors_origins = {"*"};
  if (o.http_threads == 0) o.http_threads = static_cast<int>(o.max_streams) + 8;
  if (static_cast<std::size_t>(o.http_threads) <= o.max_streams) {
    throw flags::UsageError("--http-threads must exceed --max-streams, or streams starve the API");
  }
  return o;
}

std::string Usage() {
  return "usage: subfdc-server [options]\n"
         "       subfdc-server --healthcheck [--host H] [--port N]   exit 0 when the server "
         "answers\n"
         "Serves the subfdc HTTP/JSON API (GET /openapi.json). SIGTERM or SIGINT stops it.\n"
         "Every option with a value can also be set as an environment variable (--max-streams: "
         "SUBFDC_MAX_STREAMS).\n\n" +
         Options().Help(ServerOptions{});
}

}  // namespace subfdc::server
