#include "server/options.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace subfdc::server {

namespace {

struct Option {
  const char* name;  // --name; environment SUBFDC_NAME
  const char* help;
  std::function<void(ServerOptions&, const std::string&)> set;
};

[[noreturn]] void Bad(const std::string& name, const std::string& value, const std::string& rule) {
  throw std::invalid_argument("--" + name + " = '" + value + "': " + rule);
}

long long Integer(const std::string& name, const std::string& value, long long lo, long long hi) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(value, &used);
  } catch (const std::exception&) {
    Bad(name, value, "must be an integer");
  }
  if (used != value.size()) Bad(name, value, "must be an integer");
  if (v < lo || v > hi) {
    Bad(name, value, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

double Number(const std::string& name, const std::string& value, double lo, double hi) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    Bad(name, value, "must be a number");
  }
  if (used != value.size() || !std::isfinite(v)) Bad(name, value, "must be a finite number");
  if (v < lo || v > hi) {
    Bad(name, value, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

// Option setters; `name` is the option as the user writes it (for messages).
// The token file's content, without the trailing newline editors add. The message names the
// file, never what it holds.
std::string ReadTokenFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Bad("token-file", path, "must be a readable file");
  std::ostringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
  if (token.empty()) Bad("token-file", path, "must hold a non-empty token");
  for (const char c : token) {
    if (c <= ' ' || c == 0x7f)
      Bad("token-file", path, "the token must be printable without spaces");
  }
  return token;
}

#define SUBFDC_INT(name, field, lo, hi)                                 \
  [](ServerOptions& o, const std::string& v) {                          \
    o.field = static_cast<decltype(o.field)>(Integer(name, v, lo, hi)); \
  }
#define SUBFDC_NUM(name, field, lo, hi) \
  [](ServerOptions& o, const std::string& v) { o.field = Number(name, v, lo, hi); }
#define SUBFDC_ON_OFF(name, field)                                  \
  [](ServerOptions& o, const std::string& v) {                      \
    if (v != "on" && v != "off") Bad(name, v, "must be on or off"); \
    o.field = v == "on";                                            \
  }

const std::vector<Option>& Options() {
  static const std::vector<Option> options = {
      {"host", "address to listen on (127.0.0.1)",
       [](ServerOptions& o, const std::string& v) {
         if (v.empty()) Bad("host", v, "must not be empty");
         o.host = v;
       }},
      {"port", "TCP port (8080)", SUBFDC_INT("port", port, 1, 65535)},
      {"workers", "simulation worker threads (2)", SUBFDC_INT("workers", workers, 1, 256)},
      {"worker-nice", "nice increment of the simulation threads; 0 = same as HTTP (10)",
       SUBFDC_INT("worker-nice", worker_nice, 0, 19)},
      {"campaign-threads", "threads of one running campaign (2)",
       SUBFDC_INT("campaign-threads", campaign_threads, 1, 256)},
      {"http-threads", "threads answering requests; 0 = max-streams + 8 (0)",
       SUBFDC_INT("http-threads", http_threads, 0, 1024)},
      {"max-body-bytes", "largest request body; larger gets 413 (8388608)",
       SUBFDC_INT("max-body-bytes", max_body_bytes, 1024, 1LL << 32)},
      {"max-run-duration-s", "longest simulated run, s (2000)",
       SUBFDC_NUM("max-run-duration-s", max_run_duration_s, 1.0, 20000.0)},
      {"max-campaign-runs", "most runs in one campaign (2500)",
       SUBFDC_INT("max-campaign-runs", max_campaign_runs, 1, 100000)},
      {"max-calibration-runs", "most runs in one calibration or evaluation (10000)",
       SUBFDC_INT("max-calibration-runs", max_calibration_runs, 20, 100000)},
      {"max-queued-jobs", "jobs waiting for a worker; more gets 429 (16)",
       SUBFDC_INT("max-queued-jobs", max_queued_jobs, 0, 100000)},
      {"max-retained-jobs", "finished jobs kept, oldest removed first (64)",
       SUBFDC_INT("max-retained-jobs", max_retained_jobs, 1, 1000000)},
      {"max-retained-bytes", "estimated memory of finished jobs kept (1073741824)",
       SUBFDC_INT("max-retained-bytes", max_retained_bytes, 1 << 20, 1LL << 40)},
      {"max-retained-age-s", "finished jobs older than this are removed, s (604800)",
       SUBFDC_NUM("max-retained-age-s", max_retained_age_s, 0.1, 1e9)},
      {"max-streams", "open block streams; more gets 429 (8)",
       SUBFDC_INT("max-streams", max_streams, 1, 1000)},
      {"max-job-wall-s", "wall time a run or campaign may take; then it fails, s (600)",
       SUBFDC_NUM("max-job-wall-s", max_job_wall_s, 0.1, 86400.0)},
      {"shutdown-grace-s", "on SIGTERM, how long running jobs may finish, s (10)",
       SUBFDC_NUM("shutdown-grace-s", shutdown_grace_s, 0.0, 3600.0)},
      {"monitor-timeout-s", "longest /v1/monitor computation, s (60)",
       SUBFDC_NUM("monitor-timeout-s", monitor_timeout_s, 0.1, 3600.0)},
      {"render", "on or off; off answers plot requests with 503 (on)",
       SUBFDC_ON_OFF("render", render)},
      {"warm-renderers", "on or off; on draws every figure once per renderer at start-up (on)",
       SUBFDC_ON_OFF("warm-renderers", warm_renderers)},
      {"token-file", "file holding the bearer token POST/DELETE need (none; or SUBFDC_TOKEN)",
       [](ServerOptions& o, const std::string& v) { o.access.token = ReadTokenFile(v); }},
      {"cors-origin", "allowed CORS origin, repeatable; * = any (* without a token, none with)",
       [](ServerOptions& o, const std::string& v) {
         if (v.empty()) Bad("cors-origin", v, "must not be empty");
         o.access.cors_origins.push_back(v);
         o.cors_configured = true;
       }},
      {"read-timeout-s", "longest wait for one read of a request body, s (10)",
       SUBFDC_NUM("read-timeout-s", read_timeout_s, 0.05, 3600.0)},
      {"write-timeout-s", "longest wait for a client to take response bytes, s (10)",
       SUBFDC_NUM("write-timeout-s", write_timeout_s, 0.05, 3600.0)},
      {"keep-alive-timeout-s", "idle time of a kept-alive connection, s (2)",
       SUBFDC_NUM("keep-alive-timeout-s", keep_alive_timeout_s, 0.05, 3600.0)},
      {"header-timeout-s", "request line and headers must arrive whole within, s; else 408 (5)",
       SUBFDC_NUM("header-timeout-s", header_timeout_s, 0.05, 3600.0)},
      {"min-body-rate-bytes-s",
       "slowest average body rate after header-timeout-s of grace, B/s; else 408 (8192)",
       SUBFDC_NUM("min-body-rate-bytes-s", min_body_rate_bytes_s, 1.0, 1e12)},
      {"max-connections", "open client connections; beyond, a waiting one is dropped (4096)",
       SUBFDC_INT("max-connections", max_connections, 1, 1000000)},
      {"max-connections-per-client", "open connections per client address (1024)",
       SUBFDC_INT("max-connections-per-client", max_connections_per_client, 1, 1000000)},
      {"data-dir", "jobs database, plot files, shader cache ($TMPDIR/subfdc-server)",
       [](ServerOptions& o, const std::string& v) {
         if (v.empty()) Bad("data-dir", v, "must not be empty");
         o.data_dir = v;
       }},
      {"persist", "on or off; off keeps jobs in memory only, lost at exit (on)",
       SUBFDC_ON_OFF("persist", persist)},
  };
  return options;
}

#undef SUBFDC_INT
#undef SUBFDC_NUM
#undef SUBFDC_ON_OFF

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
  for (const auto& option : Options()) {
    if (const char* value = std::getenv(EnvName(option.name).c_str())) {
      try {
        option.set(o, value);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(EnvName(option.name) + " (environment): " + e.what());
      }
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      o.help = true;
      continue;
    }
    if (arg == "--protect-reads") {
      o.access.protect_reads = true;
      continue;
    }
    if (arg == "--healthcheck") {
      o.healthcheck = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + arg + "'");
    std::string name = arg.substr(2), value;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else {
      if (i + 1 >= args.size()) throw std::invalid_argument("--" + name + " needs a value");
      value = args[++i];
    }
    bool known = false;
    for (const auto& option : Options()) {
      if (name == option.name) {
        option.set(o, value);
        known = true;
      }
    }
    if (!known) throw std::invalid_argument("unknown option --" + name + " (see --help)");
  }
  if (o.access.protect_reads && o.access.token.empty()) {
    throw std::invalid_argument("--protect-reads needs a token (--token-file or SUBFDC_TOKEN)");
  }
  if (!o.cors_configured && o.access.token.empty()) o.access.cors_origins = {"*"};
  if (o.http_threads == 0) o.http_threads = static_cast<int>(o.max_streams) + 8;
  if (static_cast<std::size_t>(o.http_threads) <= o.max_streams) {
    throw std::invalid_argument(
        "--http-threads must exceed --max-streams, or streams starve the API");
  }
  return o;
}

std::string Usage() {
  std::string text =
      "usage: subfdc-server [options]\n"
      "       subfdc-server --healthcheck [--host H] [--port N]   exit 0 when the server answers\n"
      "Serves the subfdc HTTP/JSON API (GET /openapi.json). SIGTERM or SIGINT stops it.\n"
      "Every option can also be set as an environment variable (--max-streams: "
      "SUBFDC_MAX_STREAMS).\n\n"
      "  --protect-reads\tGET endpoints (but /healthz, /readyz) need the token too\n";
  for (const auto& option : Options()) {
    text += "  --" + std::string(option.name) + " V\t" + option.help + "\n";
  }
  return text;
}

}  // namespace subfdc::server
