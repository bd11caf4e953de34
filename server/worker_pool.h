#pragma once
// The bounded pool that runs simulations, campaigns and monitor computations: a fixed number of
// threads and a queue of at most max_queued tasks. HTTP threads only submit; a full queue is the
// caller's 429.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace subfdc::server {

class WorkerPool {
 public:
  struct Task {
    std::function<void()> run;
    std::function<void()> drop;  ///< Called instead of run when the pool stops before it runs.
  };

  /// `nice` > 0 lowers the worker threads' scheduling priority by that much (setpriority on each
  /// thread; campaign threads they start inherit it), so on a busy machine the HTTP threads
  /// (health checks, status polls, streams) are served before the simulations.
  WorkerPool(int threads, std::size_t max_queued, int nice = 0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Queues a task; false when the queue is full or the pool is stopping. `obsolete`, if given,
  /// says when a waiting task need not run any more (its job was cancelled while it waited): such
  /// a task is removed without running and no longer holds a queue place, so a client that
  /// cancels a queued job may submit another at once.
  bool TrySubmit(Task task, std::function<bool()> obsolete = nullptr);
  std::size_t queued() const;
  std::size_t running() const;
  int threads() const { return static_cast<int>(threads_.size()); }

  /// Drops the queued tasks, lets the running ones finish for up to `grace`, then calls
  /// `cancel_running` once and joins the threads.
  void Shutdown(std::chrono::milliseconds grace, const std::function<void()>& cancel_running);

 private:
  struct Queued {
    Task task;
    std::function<bool()> obsolete;
  };
  void Loop();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<Queued> queue_;
  std::size_t max_queued_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace subfdc::server
