#include "server/worker_pool.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace subfdc::server {

WorkerPool::WorkerPool(int threads, std::size_t max_queued, int nice) : max_queued_(max_queued) {
  for (int i = 0; i < threads; ++i) {
    threads_.emplace_back([this, nice] {
      // Linux keeps the nice value per thread; raising it needs no privilege. A failure only
      // leaves the default priority.
      if (nice > 0) {
        setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice);
      }
      Loop();
    });
  }
}

WorkerPool::~WorkerPool() {
  Shutdown(std::chrono::milliseconds(0), [] {});
}

bool WorkerPool::TrySubmit(Task task, std::function<bool()> obsolete) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::erase_if(queue_, [](const Queued& q) { return q.obsolete && q.obsolete(); });
    // A task that an idle worker takes at once does not wait in the queue.
    const std::size_t idle = threads_.size() - running_;
    if (stopping_ || queue_.size() >= max_queued_ + idle) return false;
    queue_.push_back({std::move(task), std::move(obsolete)});
  }
  wake_.notify_one();
  return true;
}

std::size_t WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

std::size_t WorkerPool::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_;
}

void WorkerPool::Loop() {
  for (;;) {
    Task task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      task = std::move(queue_.front().task);
      queue_.pop_front();
      ++running_;
    }
    task.run();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    idle_.notify_all();
  }
}

void WorkerPool::Shutdown(std::chrono::milliseconds grace,
                          const std::function<void()>& cancel_running) {
  std::deque<Queued> dropped;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (threads_.empty()) return;
    stopping_ = true;
    dropped.swap(queue_);
  }
  for (auto& q : dropped) {
    if (q.task.drop) q.task.drop();
  }
  wake_.notify_all();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!idle_.wait_for(lock, grace, [this] { return running_ == 0; })) {
      lock.unlock();
      cancel_running();
    }
  }
  for (auto& t : threads_) t.join();
  threads_.clear();
}

}  // namespace subfdc::server
