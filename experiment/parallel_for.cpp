#include "experiment/parallel_for.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace subfdc::experiment {

[[noreturn]] void RethrowNamingTheItem(std::size_t item, const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    throw std::runtime_error("item " + std::to_string(item) + ": " + e.what());
  } catch (...) {
    throw std::runtime_error("item " + std::to_string(item) +
                             ": an exception not derived from std::exception");
  }
}

void ParallelFor(std::size_t n, int threads, const std::atomic<bool>* cancel,
                 const std::function<void(std::size_t)>& on_done,
                 const std::function<void(std::size_t)>& body, ItemFailure failure) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::size_t done = 0;
  std::size_t failed_item = n;
  std::exception_ptr error;
  auto cancelled = [&] { return cancel && cancel->load(std::memory_order_relaxed); };
  auto work = [&] {
    for (;;) {
      if (failed.load() || cancelled()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        body(i);
        const std::lock_guard lock(mutex);
        ++done;
        if (on_done) on_done(done);
      } catch (...) {
        const std::lock_guard lock(mutex);
        failed.store(true);
        if (i < failed_item) {
          failed_item = i;
          error = std::current_exception();
        }
        return;
      }
    }
  };
  const auto count = static_cast<std::size_t>(std::max(1, threads));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < std::min(count, std::max<std::size_t>(n, 1)); ++t) {
    pool.emplace_back(work);
  }
  work();
  for (auto& thread : pool) thread.join();
  if (error) {
    if (failure == ItemFailure::kRethrowAsThrown) std::rethrow_exception(error);
    RethrowNamingTheItem(failed_item, error);
  }
  if (done < n && cancelled()) throw Cancelled();
}

}  // namespace subfdc::experiment
