#pragma once
// Independent items on a few threads, for the Monte Carlo loops of calibration and evaluation:
// items are taken in index order, each body writes only its own result slot, so results do not
// depend on the thread count.

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <stdexcept>

namespace subfdc::experiment {

/// Thrown by ParallelFor when `cancel` became true before every item ran.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// How ParallelFor passes on a body's exception.
enum class ItemFailure {
  /// As std::runtime_error("item i: " + what()): for loops over many runs, where the index is
  /// what tells the caller which run failed.
  kNameTheItem,
  /// The exception itself, type and message as thrown: for a few parts of one computation, whose
  /// caller catches what the part throws.
  kRethrowAsThrown,
};

/// Throws `error` as ItemFailure::kNameTheItem passes on item `item`'s: std::runtime_error("item
/// " + item + ": " + what()), or "... an exception not derived from std::exception". For a
/// caller whose items hand their results on, where a failure can belong to another item than
/// the one whose body it escaped.
[[noreturn]] void RethrowNamingTheItem(std::size_t item, const std::exception_ptr& error);

/// Runs body(i) for i = 0 .. n-1 on max(1, threads) threads. `on_done(count)` (optional) is
/// called after each item, serialized; its exception counts as that item's. The first exception
/// stops the taking of further items, and once every thread has stopped, the exception of the
/// lowest failed index is passed on as `failure` says; it wins over Cancelled. For a body whose
/// failure depends on its index alone, that is the lowest failing index of all n, whatever the
/// thread count and timing: items are taken in index order and every item taken runs to its
/// end. (Which item's on_done throws depends on timing.) Cancelled is thrown when `cancel` became
/// true before every item ran and no item failed.
void ParallelFor(std::size_t n, int threads, const std::atomic<bool>* cancel,
                 const std::function<void(std::size_t)>& on_done,
                 const std::function<void(std::size_t)>& body,
                 ItemFailure failure = ItemFailure::kNameTheItem);

}  // namespace subfdc::experiment
