#pragma once
// One client connection as the connection front (server/connection_front.h) holds it, and the
// httplib::Stream a worker thread serves one request of it through. The stream reads what the
// front has buffered first (at least the whole request head), then the socket, under the body
// deadline; it records how much of the declared body httplib consumed, so an answer given before
// the body was read never leaves that body on a kept-alive connection.

// Eigen before httplib: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen headers
// included after it.
// clang-format off
#include <Eigen/Dense>
#include <httplib.h>
// clang-format on

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace subfdc::server {

using SteadyClock = std::chrono::steady_clock;

/// `s` seconds as a steady-clock duration.
inline SteadyClock::duration SecondsToDuration(double s) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

/// The limits of one connection, times in seconds (options.h documents each).
struct ConnectionLimits {
  double header_timeout_s = 5.0;          ///< Request line and headers, whole.
  double min_body_rate_bytes_s = 8192.0;  ///< Average body rate after header_timeout_s of grace.
  double read_timeout_s = 10.0;           ///< Longest wait for one read of a body.
  double write_timeout_s = 10.0;          ///< Longest wait for the client to take bytes.
  double keep_alive_timeout_s = 2.0;      ///< Idle time between requests.
  /// A body declared larger is never read: httplib answers 413 and the connection is closed.
  std::uint64_t max_body_bytes = 8u << 20;
};

/// A client connection. The front owns it; while a worker serves a request (kBusy) only that
/// worker touches it. A worker that keeps the connection alive hands it back by storing kWaiting
/// (after every other field it wrote), so `state` is atomic: the front reads it while sweeping.
struct Connection {
  enum class State { kWaiting, kBusy, kLingering };

  int fd = -1;
  std::string remote_ip, local_ip;
  int remote_port = 0, local_port = 0;
  /// Bytes read from the socket and not yet consumed by httplib, from `offset` on.
  std::string buffer;
  std::size_t offset = 0;
  std::atomic<State> state{State::kWaiting};
  SteadyClock::time_point opened;    ///< Accepted (eviction prefers the oldest).
  SteadyClock::time_point deadline;  ///< Of the current state (headers, idle, lingering).
  bool kept_alive = false;           ///< Served a request before: idle until the first byte.
  bool request_started = false;      ///< A byte of the current request arrived.
  bool watched = false;              ///< In the front's epoll set (armed or not).
  std::size_t served = 0;            ///< Requests answered on it.

  /// Length of the unconsumed request head (request line, headers, blank line), or nullopt
  /// while it is incomplete.
  std::optional<std::size_t> HeadLength() const;
  /// Drops the consumed bytes.
  void Compact();
};

/// httplib's view of one request on `Connection` (cpp-httplib 0.11 reads through a Stream).
class ConnectionStream final : public httplib::Stream {
 public:
  /// `head_deadline` bounds any read before the headers are parsed.
  ConnectionStream(Connection& connection, const ConnectionLimits& limits,
                   SteadyClock::time_point head_deadline);

  bool is_readable() const override;
  bool is_writable() const override;
  /// From the buffer, else from the socket within the read and body-rate deadlines; -1 when a
  /// deadline passes (BodyTooSlow tells which) or the socket fails, 0 at end of stream.
  ssize_t read(char* ptr, size_t size) override;
  /// Waits up to write_timeout_s each time the socket's send buffer is full. After CoalesceHead,
  /// the next write (the response head) is held and goes out with the one after it (the body).
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override;

  /// Called once httplib has parsed the request's headers (setup_request): what follows is the
  /// body the headers declare, due at min_body_rate_bytes_s after header_timeout_s of grace.
  void BeginBody(const httplib::Request& request);
  /// Whether the headers were parsed and the declared body consumed to its end. A body with a
  /// Transfer-Encoding (chunked) counts as never complete: its end is httplib's to find, so such
  /// a connection is closed after the answer.
  bool BodyComplete() const;
  /// Whether a read failed because the body came slower than min_body_rate_bytes_s.
  bool BodyTooSlow() const { return body_too_slow_; }
  /// For an answer whose body is in memory (called once its headers are final): httplib writes
  /// the head and the body in two writes, which with TCP_NODELAY are two segments and two
  /// wake-ups of the client; the head is held and sent with the body in one sendmsg instead.
  /// Streamed answers are not held, so their head leaves before the first chunk is ready.
  void CoalesceHead() { hold_head_ = true; }
  /// Sends a held head that no body followed (a HEAD request, an empty body); false when the
  /// socket fails or write_timeout_s passes.
  bool Flush();

 private:
  Connection& c_;
  const ConnectionLimits& limits_;
  SteadyClock::time_point head_deadline_;
  bool headers_parsed_ = false;
  bool transfer_coded_ = false;
  std::uint64_t content_length_ = 0;
  std::uint64_t body_read_ = 0;
  SteadyClock::time_point body_start_;
  bool body_too_slow_ = false;
  bool hold_head_ = false;
  std::string held_;  ///< The held head, from held_offset_ on not yet sent.
  std::size_t held_offset_ = 0;
};

/// The stream the calling worker thread is serving, or null (the routes' post-routing and error
/// handlers ask it whether the body was read).
ConnectionStream* ActiveStream();

/// Makes `stream` the calling thread's ActiveStream for its lifetime.
class ActiveStreamScope {
 public:
  explicit ActiveStreamScope(ConnectionStream* stream);
  ~ActiveStreamScope();
  ActiveStreamScope(const ActiveStreamScope&) = delete;
  ActiveStreamScope& operator=(const ActiveStreamScope&) = delete;
};

}  // namespace subfdc::server
