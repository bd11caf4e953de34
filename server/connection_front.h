#pragma once
// The connection front: one epoll thread accepts every connection and holds it while its request
// head (request line and headers) arrives, so an idle or trickling client costs a file descriptor
// and a buffer, never a thread. A request whose head is complete within header_timeout_s goes to
// a worker thread, which lets httplib read its body (at min_body_rate_bytes_s) and answer; the
// connection then comes back to the front to wait for its next request. GET /healthz, /readyz and
// /metrics have a thread of their own, so the probes answer while every worker is busy. (httplib
// alone holds a thread per connection for the connection's life: docs/design-notes.md#cpp-httplib.)
//
// Every connection is in the epoll set with EPOLLONESHOT: one readiness event disarms it, so a
// connection being served raises none, and a worker that keeps a connection alive re-arms it
// itself (one epoll_ctl) instead of handing it back through the front's queue, which cost a
// wake-up of the front and two epoll_ctl calls per request. Closing and lingering stay with the
// front, which owns the connection table.
//
// Limits (docs/api.md, "Connections"): max_connections in all and max_connections_per_client per
// remote address. A connection beyond either takes the place of the oldest one of the same
// address (or, for the total, of the address holding the most) that is waiting for a request; only
// when none waits is the new one refused at once with 429 (its address) or 503 (in all) and
// Retry-After. A head that misses its deadline gets 408 and the connection closes (silently when
// nothing of a request came); a head beyond kMaxHeadBytes gets 431. A connection the server closes
// after an answer is shut down for writing and read to its end for up to kLingerS first, so the
// answer is not destroyed by a reset. Every such close is counted in
// subfdc_connections_closed_total.

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "server/connection.h"
#include "server/metrics.h"

namespace subfdc::server {

/// cpp-httplib's Server with its per-request entry point opened to the front (protected there,
/// for its own SSL server). httplib ends every streamed answer once its listening socket is
/// invalid (its stop()), so the front names its own socket there while it serves.
class HostedServer : public httplib::Server {
 public:
  using httplib::Server::process_request;
  void SetListeningSocket(socket_t fd) { svr_sock_ = fd; }
};

struct FrontLimits {
  ConnectionLimits connection;
  std::size_t max_connections = 4096;
  std::size_t max_connections_per_client = 1024;
  int worker_threads = 16;  ///< Threads serving requests (the probes have one more of their own).
  /// Requests on one connection; the last answer says Connection: close.
  std::size_t max_requests_per_connection = 100;
};

class ConnectionFront {
 public:
  /// Largest request head; larger gets 431 (httplib limits a request line and each header line
  /// to 8 KiB anyway).
  static constexpr std::size_t kMaxHeadBytes = 64 * 1024;
  /// Longest time a closing connection is read to its end after its answer.
  static constexpr double kLingerS = 2.0;

  ConnectionFront(HostedServer& server, FrontLimits limits, Metrics& metrics);
  ~ConnectionFront();
  ConnectionFront(const ConnectionFront&) = delete;
  ConnectionFront& operator=(const ConnectionFront&) = delete;

  /// Binds `host`:`port` and listens with the system's largest backlog; false (errno set) when
  /// it cannot.
  bool Listen(const std::string& host, int port);
  /// The port listened on (the one the system chose for port 0).
  int port() const { return port_; }
  /// Serves until Stop(); then closes every connection and joins the worker threads.
  void Run();
  /// Makes Run return once the requests being answered are done. Thread-safe.
  void Stop();

 private:
  enum class Outcome { kKeepAlive, kLinger, kClose };
  struct Lane {
    std::deque<Connection*> queue;
  };

  void Accept();
  void Admit(int fd);
  bool MakeRoom(const std::string& ip);
  void OnReadable(Connection& c);
  void Dispatch(Connection& c);
  void TakeBack();
  void Sweep();
  void StartLinger(Connection& c);
  void Close(Connection& c, const char* reason);
  void Watch(Connection& c);
  void Rearm(int fd);
  void Queue(Connection& c);
  void Wake();
  void Work(bool probes_only);
  Outcome Serve(Connection& c);
  void Finish(Connection* c, Outcome outcome);

  HostedServer& server_;
  const FrontLimits limits_;
  Metrics& metrics_;
  int listen_fd_ = -1, epoll_fd_ = -1, wake_fd_ = -1;
  int port_ = 0;

  // Front thread only.
  std::unordered_map<int, std::unique_ptr<Connection>> connections_;
  std::unordered_map<std::string, std::size_t> per_client_;
  SteadyClock::time_point last_sweep_;

  // Shared with the workers.
  std::mutex mutex_;
  // One wake-up per request (notify_one): with hundreds of workers, waking all of them for each
  // request costs more than the request.
  std::condition_variable work_ready_, probe_ready_;
  Lane requests_, probes_;
  std::vector<std::pair<Connection*, Outcome>> finished_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace subfdc::server
