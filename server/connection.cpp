#include "server/connection.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace subfdc::server {

namespace {

thread_local ConnectionStream* active_stream = nullptr;

// Milliseconds from now to `deadline`, at least 0 (poll's timeout).
int MillisUntil(SteadyClock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1 << 30));
}

// Whether `fd` becomes ready for `events` before `deadline`.
bool WaitFor(int fd, short events, SteadyClock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, MillisUntil(deadline));
    if (n > 0) return true;
    if (n == 0 || errno != EINTR) return false;
  }
}

}  // namespace

std::optional<std::size_t> Connection::HeadLength() const {
  const std::size_t end = buffer.find("\r\n\r\n", offset);
  if (end == std::string::npos) return std::nullopt;
  return end + 4 - offset;
}

void Connection::Compact() {
  buffer.erase(0, offset);
  offset = 0;
}

ConnectionStream::ConnectionStream(Connection& connection, const ConnectionLimits& limits,
                                   SteadyClock::time_point head_deadline)
    : c_(connection), limits_(limits), head_deadline_(head_deadline) {}

bool ConnectionStream::is_readable() const {
  if (c_.offset < c_.buffer.size()) return true;
  return WaitFor(c_.fd, POLLIN, SteadyClock::now() + SecondsToDuration(limits_.read_timeout_s));
}

bool ConnectionStream::is_writable() const {
  if (!WaitFor(c_.fd, POLLOUT, SteadyClock::now() + SecondsToDuration(limits_.write_timeout_s))) {
    return false;
  }
  // A readable socket with nothing to read is one the client closed.
  pollfd p{c_.fd, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return true;
  char byte;
  return ::recv(c_.fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT) != 0;
}

ssize_t ConnectionStream::read(char* ptr, size_t size) {
  // httplib would read and discard an over-limit body before its 413; refuse it instead.
  if (headers_parsed_ && !transfer_coded_ && content_length_ > limits_.max_body_bytes) return -1;
  if (c_.offset < c_.buffer.size()) {
    const std::size_t n = std::min(size, c_.buffer.size() - c_.offset);
    std::memcpy(ptr, c_.buffer.data() + c_.offset, n);
    c_.offset += n;
    if (headers_parsed_) body_read_ += n;
    return static_cast<ssize_t>(n);
  }
  for (;;) {
    const ssize_t n = ::recv(c_.fd, ptr, size, MSG_DONTWAIT);
    if (n >= 0) {
      if (headers_parsed_) body_read_ += static_cast<std::uint64_t>(n);
      return n;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
    // bytes due by t: min_rate * (t - body_start - header_timeout), so the next byte is due at
    // body_start + header_timeout + body_read / min_rate.
    SteadyClock::time_point due = head_deadline_;
    if (headers_parsed_) {
      due = body_start_ +
            SecondsToDuration(limits_.header_timeout_s +
                              static_cast<double>(body_read_) / limits_.min_body_rate_bytes_s);
    }
    const auto per_read = SteadyClock::now() + SecondsToDuration(limits_.read_timeout_s);
    if (!WaitFor(c_.fd, POLLIN, std::min(due, per_read))) {
      body_too_slow_ = headers_parsed_ && due <= per_read;
      return -1;
    }
  }
}

ssize_t ConnectionStream::write(const char* ptr, size_t size) {
  if (hold_head_) {
    hold_head_ = false;
    held_.assign(ptr, size);
    held_offset_ = 0;
    return static_cast<ssize_t>(size);
  }
  for (;;) {
    ssize_t n = 0;
    const std::size_t held = held_.size() - held_offset_;
    if (held > 0) {
      iovec parts[2] = {{held_.data() + held_offset_, held}, {const_cast<char*>(ptr), size}};
      msghdr message{};
      message.msg_iov = parts;
      message.msg_iovlen = 2;
      n = ::sendmsg(c_.fd, &message, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n >= 0) {
        const std::size_t of_head = std::min(held, static_cast<std::size_t>(n));
        held_offset_ += of_head;
        if (held_offset_ < held_.size()) continue;  // part of the head went: send the rest
        held_.clear();
        held_offset_ = 0;
        return n - static_cast<ssize_t>(of_head);  // bytes of `ptr` sent (0 is fine: called again)
      }
    } else {
      n = ::send(c_.fd, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n >= 0) return n;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
    if (!WaitFor(c_.fd, POLLOUT, SteadyClock::now() + SecondsToDuration(limits_.write_timeout_s))) {
      return -1;
    }
  }
}

bool ConnectionStream::Flush() {
  // With nothing after it, write sends what is left of the head.
  return held_.empty() || write(nullptr, 0) >= 0;
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = c_.remote_ip;
  port = c_.remote_port;
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
  ip = c_.local_ip;
  port = c_.local_port;
}

socket_t ConnectionStream::socket() const {
  return c_.fd;
}

void ConnectionStream::BeginBody(const httplib::Request& request) {
  headers_parsed_ = true;
  body_start_ = SteadyClock::now();
  // Any Transfer-Encoding wins over Content-Length (RFC 9112 6.3); httplib reads the first
  // Content-Length the same way.
  transfer_coded_ = request.has_header("Transfer-Encoding");
  content_length_ = request.get_header_value<std::uint64_t>("Content-Length");
}

bool ConnectionStream::BodyComplete() const {
  return headers_parsed_ && !transfer_coded_ && body_read_ >= content_length_;
}

ConnectionStream* ActiveStream() {
  return active_stream;
}

ActiveStreamScope::ActiveStreamScope(ConnectionStream* stream) {
  active_stream = stream;
}

ActiveStreamScope::~ActiveStreamScope() {
  active_stream = nullptr;
}

}  // namespace subfdc::server
