#include "server/connection_front.h"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "server/app.h"  // kRetryAfterS
#include "server/http_util.h"

namespace subfdc::server {

namespace {

constexpr auto kSweepPeriod = std::chrono::milliseconds(50);

void Address(const sockaddr_storage& addr, socklen_t len, std::string& ip, int& port) {
  char host[NI_MAXHOST] = "", serv[NI_MAXSERV] = "";
  if (::getnameinfo(reinterpret_cast<const sockaddr*>(&addr), len, host, sizeof host, serv,
                    sizeof serv, NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
    ip = host;
    port = std::atoi(serv);
  }
}

// Best effort: the answer goes out if the socket takes it at once (a few hundred bytes into an
// empty send buffer always fit).
void SendNow(int fd, const std::string& message) {
  [[maybe_unused]] const ssize_t n =
      ::send(fd, message.data(), message.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

// Whether the request head starts with a GET of a probe route, which the probe thread answers.
bool IsProbe(const Connection& c) {
  static const char* const kProbes[] = {"GET /healthz", "GET /readyz", "GET /metrics"};
  const std::string_view head(c.buffer.data() + c.offset, c.buffer.size() - c.offset);
  for (const std::string_view probe : kProbes) {
    if (head.size() > probe.size() && head.compare(0, probe.size(), probe) == 0 &&
        (head[probe.size()] == ' ' || head[probe.size()] == '?')) {
      return true;
    }
  }
  return false;
}

}  // namespace

ConnectionFront::ConnectionFront(HostedServer& server, FrontLimits limits, Metrics& metrics)
    : server_(server), limits_(std::move(limits)), metrics_(metrics) {
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_fd_ < 0 || wake_fd_ < 0) throw std::system_error(errno, std::generic_category());
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = wake_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);
}

ConnectionFront::~ConnectionFront() {
  for (auto& [fd, c] : connections_) ::close(fd);
  for (const int fd : {listen_fd_, epoll_fd_, wake_fd_}) {
    if (fd >= 0) ::close(fd);
  }
}

bool ConnectionFront::Listen(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) {
    errno = EADDRNOTAVAIL;
    return false;
  }
  for (addrinfo* a = found; a && listen_fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    // The kernel drops SYNs beyond the backlog and clients wait 1, 2, 4 s to retry: take the
    // system's largest.
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, SOMAXCONN) == 0) {
      listen_fd_ = fd;
    } else {
      const int error = errno;
      ::close(fd);
      errno = error;
    }
  }
  ::freeaddrinfo(found);
  if (listen_fd_ < 0) return false;
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  std::string ip;
  Address(addr, len, ip, port_);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = listen_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &ev);
  return true;
}

void ConnectionFront::Run() {
  server_.SetListeningSocket(listen_fd_);
  last_sweep_ = SteadyClock::now();
  workers_.emplace_back([this] { Work(true); });
  for (int i = 0; i < limits_.worker_threads; ++i) workers_.emplace_back([this] { Work(false); });
  std::vector<epoll_event> events(256);
  for (;;) {
    const int n = ::epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()),
                               static_cast<int>(kSweepPeriod.count()));
    for (int i = 0; i < n; ++i) {
      const int fd = events[static_cast<std::size_t>(i)].data.fd;
      if (fd == listen_fd_) {
        Accept();
      } else if (fd == wake_fd_) {
        TakeBack();
      } else if (const auto it = connections_.find(fd); it != connections_.end()) {
        if (it->second->state != Connection::State::kBusy) OnReadable(*it->second);
      }
    }
    Sweep();
    metrics_.SetOpenConnections(static_cast<double>(connections_.size()));
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) break;
  }
  // Stop: queued requests are not started, the ones being answered finish (their own timeouts
  // bound them; open streams end as with httplib's own stop), then every connection is closed.
  server_.SetListeningSocket(INVALID_SOCKET);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Lane* lane : {&requests_, &probes_}) {
      for (Connection* c : lane->queue) finished_.emplace_back(c, Outcome::kClose);
      lane->queue.clear();
    }
  }
  work_ready_.notify_all();
  probe_ready_.notify_all();
  for (auto& worker : workers_) worker.join();
  workers_.clear();
  for (auto& [fd, c] : connections_) ::close(fd);
  connections_.clear();
  per_client_.clear();
  finished_.clear();
  metrics_.SetOpenConnections(0);
}

void ConnectionFront::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  Wake();
}

void ConnectionFront::Wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void ConnectionFront::Accept() {
  for (int i = 0; i < 256; ++i) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      Admit(fd);
      continue;
    }
    if (errno == EINTR || errno == ECONNABORTED) continue;
    // Out of descriptors (the limit is sized for max_connections, so something else holds
    // them): the connection waits in the backlog; do not spin on it.
    if (errno == EMFILE || errno == ENFILE)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return;
  }
}

void ConnectionFront::Admit(int fd) {
  auto c = std::make_unique<Connection>();
  c->fd = fd;
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    Address(addr, len, c->remote_ip, c->remote_port);
  }
  len = sizeof addr;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    Address(addr, len, c->local_ip, c->local_port);
  }
  const auto refuse = [&](int status, const char* detail, const char* reason) {
    SendNow(fd, ProblemMessage(status, detail, kRetryAfterS));
    ::shutdown(fd, SHUT_WR);
    ::close(fd);
    metrics_.CountConnectionClosed(reason);
  };
  const auto held = per_client_.find(c->remote_ip);
  if (held != per_client_.end() && held->second >= limits_.max_connections_per_client &&
      !MakeRoom(c->remote_ip)) {
    refuse(429, "this address holds max_connections_per_client connections, all busy",
           "refused_client_limit");
    return;
  }
  if (connections_.size() >= limits_.max_connections && !MakeRoom({})) {
    refuse(503, "the server holds max_connections connections, all busy", "refused_total_limit");
    return;
  }
  const int yes = 1;
  // Streams write one small chunk per block: without TCP_NODELAY, Nagle holds each chunk until
  // the client's delayed ACK (40 ms on Linux) arrives.
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  c->opened = SteadyClock::now();
  c->deadline = c->opened + SecondsToDuration(limits_.connection.header_timeout_s);
  ++per_client_[c->remote_ip];
  Connection& ref = *c;
  connections_.emplace(fd, std::move(c));
  Watch(ref);
}

bool ConnectionFront::MakeRoom(const std::string& ip) {
  // The cheapest to lose: lingering before waiting, the address holding the most, the oldest.
  Connection* victim = nullptr;
  const auto rank = [this](const Connection& c) {
    return std::make_tuple(c.state == Connection::State::kLingering, per_client_[c.remote_ip],
                           SteadyClock::time_point::max() - c.opened);
  };
  for (auto& [fd, c] : connections_) {
    if (c->state == Connection::State::kBusy || (!ip.empty() && c->remote_ip != ip)) continue;
    if (!victim || rank(*c) > rank(*victim)) victim = c.get();
  }
  if (!victim) return false;
  Close(*victim, "evicted");
  return true;
}

void ConnectionFront::OnReadable(Connection& c) {
  char chunk[16384];
  bool eof = false;
  if (c.state == Connection::State::kLingering) {
    // A few chunks per wake-up, so a client that keeps sending cannot hold this thread.
    for (int i = 0; i < 4; ++i) {
      const ssize_t n = ::recv(c.fd, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0 || (n < 0 && errno == EINTR)) continue;
      if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
        Close(c, nullptr);
      } else {
        Watch(c);
      }
      return;
    }
    Watch(c);
    return;
  }
  while (c.buffer.size() - c.offset <= kMaxHeadBytes) {
    const ssize_t n = ::recv(c.fd, chunk, sizeof chunk, MSG_DONTWAIT);
    if (n > 0) {
      c.buffer.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    eof = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
    break;
  }
  if (c.HeadLength()) {
    Dispatch(c);
  } else if (eof) {
    Close(c, nullptr);
  } else if (c.buffer.size() - c.offset > kMaxHeadBytes) {
    SendNow(c.fd, ProblemMessage(431,
                                 "the request line and headers exceed " +
                                     std::to_string(kMaxHeadBytes) + " bytes",
                                 0));
    metrics_.CountConnectionClosed("header_too_large");
    StartLinger(c);
  } else {
    if (c.buffer.size() > c.offset && !c.request_started) {
      c.request_started = true;
      // A kept-alive connection was idle until now; its request head has the whole deadline.
      if (c.kept_alive)
        c.deadline = SteadyClock::now() + SecondsToDuration(limits_.connection.header_timeout_s);
    }
    Watch(c);  // the rest of the head
  }
}

void ConnectionFront::Dispatch(Connection& c) {
  c.state = Connection::State::kBusy;  // its readiness event disarmed it
  Queue(c);
}

void ConnectionFront::Queue(Connection& c) {
  const bool probe = IsProbe(c);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    (probe ? probes_ : requests_).queue.push_back(&c);
  }
  // A probe goes to whichever is free first: the probe thread or a worker.
  if (probe) probe_ready_.notify_one();
  work_ready_.notify_one();
}

void ConnectionFront::TakeBack() {
  std::uint64_t count = 0;
  [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &count, sizeof count);
  std::vector<std::pair<Connection*, Outcome>> finished;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished.swap(finished_);
  }
  for (auto [c, outcome] : finished) {
    c->state = Connection::State::kWaiting;
    if (outcome == Outcome::kClose) {
      Close(*c, nullptr);
    } else {
      StartLinger(*c);
    }
  }
}

void ConnectionFront::Sweep() {
  const auto now = SteadyClock::now();
  if (now - last_sweep_ < kSweepPeriod) return;
  last_sweep_ = now;
  std::vector<Connection*> due;
  for (auto& [fd, c] : connections_) {
    if (c->state != Connection::State::kBusy && c->deadline <= now) due.push_back(c.get());
  }
  for (Connection* c : due) {
    if (c->state == Connection::State::kLingering) {
      Close(*c, nullptr);
    } else if (c->request_started) {
      SendNow(c->fd, ProblemMessage(408,
                                    "the request line and headers did not arrive within "
                                    "header_timeout_s = " +
                                        nlohmann::json(limits_.connection.header_timeout_s).dump(),
                                    0));
      metrics_.CountConnectionClosed("header_timeout");
      StartLinger(*c);
    } else {
      Close(*c, c->kept_alive ? "keep_alive_idle" : "header_timeout");
    }
  }
}

void ConnectionFront::StartLinger(Connection& c) {
  ::shutdown(c.fd, SHUT_WR);
  c.state = Connection::State::kLingering;
  c.deadline = SteadyClock::now() + SecondsToDuration(kLingerS);
  c.buffer.clear();
  c.offset = 0;
  Watch(c);
}

void ConnectionFront::Close(Connection& c, const char* reason) {
  if (reason) metrics_.CountConnectionClosed(reason);
  ::close(c.fd);  // also leaves the epoll set
  const auto it = per_client_.find(c.remote_ip);
  if (it != per_client_.end() && --it->second == 0) per_client_.erase(it);
  connections_.erase(c.fd);
}

void ConnectionFront::Watch(Connection& c) {
  if (c.watched) {
    Rearm(c.fd);
    return;
  }
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
  ev.data.fd = c.fd;
  c.watched = ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, c.fd, &ev) == 0;
}

void ConnectionFront::Rearm(int fd) {
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
  ev.data.fd = fd;
  // Fails harmlessly when the front closed the descriptor meanwhile; when the number was reused,
  // it arms a connection that is armed already, or a busy one, whose event the front ignores.
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, fd, &ev);
}

void ConnectionFront::Work(bool probes_only) {
  for (;;) {
    Connection* c = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      (probes_only ? probe_ready_ : work_ready_).wait(lock, [&] {
        return stopping_ || !probes_.queue.empty() || (!probes_only && !requests_.queue.empty());
      });
      Lane* lane = !probes_only && !requests_.queue.empty() ? &requests_ : &probes_;
      if (lane->queue.empty()) return;  // stopping, nothing left
      c = lane->queue.front();
      lane->queue.pop_front();
    }
    Finish(c, Serve(*c));
  }
}

ConnectionFront::Outcome ConnectionFront::Serve(Connection& c) {
  ConnectionStream stream(c, limits_.connection, c.deadline);
  ActiveStreamScope scope(&stream);
  bool stopping = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping = stopping_;
  }
  const bool last = stopping || ++c.served >= limits_.max_requests_per_connection;
  bool client_closes = false;
  const bool ok = server_.process_request(stream, last, client_closes,
                                          [&stream](httplib::Request& request) {
                                            OfferNoBrotli(request);
                                            stream.BeginBody(request);
                                          }) &&
                  stream.Flush();
  const char* reason = stream.BodyTooSlow()     ? "body_too_slow"
                       : !stream.BodyComplete() ? "early_answer"
                                                : nullptr;
  if (reason) metrics_.CountConnectionClosed(reason);
  if (!ok) return Outcome::kClose;
  if (reason || client_closes || last) return Outcome::kLinger;
  return Outcome::kKeepAlive;
}

void ConnectionFront::Finish(Connection* c, Outcome outcome) {
  c->Compact();
  if (outcome == Outcome::kKeepAlive) {
    c->kept_alive = true;
    c->request_started = !c->buffer.empty();  // the next request arrived with this one
    c->deadline = SteadyClock::now() +
                  SecondsToDuration(c->request_started ? limits_.connection.header_timeout_s
                                                       : limits_.connection.keep_alive_timeout_s);
    if (c->HeadLength()) {
      Queue(*c);  // still busy
      return;
    }
    const int fd = c->fd;
    c->state = Connection::State::kWaiting;
    // From here the front may close (evict) the connection: only its descriptor number is used.
    Rearm(fd);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_.emplace_back(c, outcome);
  }
  Wake();
}

}  // namespace subfdc::server
