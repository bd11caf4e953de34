#pragma once
// Command-line and environment settings of subfdc-server, with the limits that keep one client
// from exhausting the machine. Every limit has a documented default (docs/api.md), an option
// --name-with-dashes and an environment variable SUBFDC_NAME_IN_CAPITALS; the option wins.

#include <cstddef>
#include <string>
#include <vector>

#include "server/auth.h"

namespace subfdc::server {

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< Loopback by default; --host 0.0.0.0 to serve a network.
  int port = 8080;
  int workers = 2;           ///< Simulation threads (the bounded worker pool).
  int worker_nice = 10;      ///< Their nice increment: HTTP threads go first on a busy machine.
  int campaign_threads = 2;  ///< Threads one campaign uses while it runs.
  int http_threads = 0;      ///< 0: max_streams + 8 (a connection holds one while it is answered).
  std::size_t max_body_bytes = 8u << 20;
  double max_run_duration_s = 2000.0;  ///< Simulated seconds per run (the paper's run is 1000 s).
  /// Memory of recorded basis runs kept for later runs of the same scenario
  /// (experiment/basis_cache.h); about 4.1 MB per 1000 s scenario at 0.125 s. 0: none.
  std::size_t basis_cache_bytes = 64u << 20;
  std::size_t max_campaign_runs = 2500;  ///< The paper's sweep (50..600 s by 0.25 s) has 2201.
  /// Simulated runs of one calibration (model + threshold runs) or one evaluation (seeds +
  /// fault seeds x kinds); the full evaluation (1,000 + 3 x 1,000) is 4,000.
  std::size_t max_calibration_runs = 10000;
  /// Memory one calibration keeps of its model runs' residuals, so that its corrected pass reads
  /// them instead of simulating those runs again (experiment::CalibrationOptions); 1 MiB a run
  /// of 1000 s. 0: the model runs are simulated again for the second pass. The result is the
  /// same bits either way. Equal to experiment::CalibrationOptions' default (a test holds it).
  std::size_t calibration_memory_bytes = std::size_t{1} << 30;
  std::size_t max_queued_jobs = 16;
  std::size_t max_retained_jobs = 64;            ///< Finished jobs kept; the oldest go first.
  std::size_t max_retained_bytes = 1024u << 20;  ///< Estimated memory of the finished jobs kept.
  double max_retained_age_s = 7 * 86400.0;       ///< Finished jobs older than this are removed.
  std::size_t max_streams = 8;                   ///< Open block streams at once.
  double max_job_wall_s = 600.0;    ///< Wall time a run or campaign may take before it fails.
  double shutdown_grace_s = 10.0;   ///< After SIGTERM, running jobs may finish this long.
  double monitor_timeout_s = 60.0;  ///< Longest wait for a /v1/monitor computation.
  bool render = true;  ///< --render off: plots answer 503 (e.g. a host without OSMesa).
  /// --warm-renderers off: no warm-up at start-up; the first plot pays for the renderer's
  /// context and shader compilation (RendererPool::StartWarmUp).
  bool warm_renderers = true;
  /// Where jobs are kept (jobs.sqlite3, artifacts/) and the Mesa shader cache; default
  /// $TMPDIR/subfdc-server (give a lasting folder: /tmp may be emptied at boot).
  std::string data_dir;
  bool persist = true;  ///< --persist off: jobs live in memory only and die with the process.
  /// Token (from --token-file or SUBFDC_TOKEN; never a plain option, which `ps` would show),
  /// --protect-reads, and the --cors-origin list (default "*" without a token, none with one).
  AccessPolicy access;
  bool cors_configured = false;       ///< A --cors-origin was given (else the default applies).
  double read_timeout_s = 10.0;       ///< Longest wait for one read of a request body.
  double write_timeout_s = 10.0;      ///< Longest wait for a client to take bytes of a response.
  double keep_alive_timeout_s = 2.0;  ///< Idle time of a kept-alive connection between requests.
  /// A request line and headers must arrive whole within this (from the connection's start, or
  /// from the first byte of a kept-alive connection's next request); else 408 and close.
  double header_timeout_s = 5.0;
  /// A body must arrive at this average rate, counted from header_timeout_s after its headers;
  /// else 408 and close.
  double min_body_rate_bytes_s = 8192.0;
  std::size_t max_connections = 4096;             ///< Open client connections in all.
  std::size_t max_connections_per_client = 1024;  ///< Open connections per remote address.
  bool healthcheck = false;  ///< --healthcheck: probe a running server's /healthz and exit.
  bool help = false;

  /// Field by field (the option tests read each default the help prints back through its option).
  bool operator==(const ServerOptions&) const = default;
};

/// Reads the environment first, then `args` (argv without the program name). Throws
/// flags::UsageError (an std::invalid_argument) naming the option, its value and the rule.
ServerOptions ParseOptions(const std::vector<std::string>& args);

/// The --help text, with every option, its range and its default (printed from ServerOptions{}).
std::string Usage();

}  // namespace subfdc::server
