#pragma once
// Recorded basis runs (sim/basis_record.h) kept across requests, so that a run of a scenario seen
// before simulates only its real vehicle, and only from the first fault on where the real vehicle
// repeats the basis until then. Bounded by a memory budget; the least recently used record goes
// first. Thread-safe: records are shared read-only, and one is recorded outside the lock, so a
// miss never holds up the threads that hit.

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>

#include "sim/basis_record.h"

namespace subfdc::experiment {

class BasisCache {
 public:
  static constexpr std::size_t kFailuresKept = 16;

  /// At most `capacity_bytes` of records (sim::BasisRecord::bytes()); 0 keeps none.
  explicit BasisCache(std::size_t capacity_bytes);

  /// The record of scenario's basis run: the cached one, or one recorded now and kept. nullptr,
  /// and nothing recorded, when the record alone would take more than a quarter of the budget;
  /// nullptr also when the scenario is invalid, its autopilot cannot be designed or its basis
  /// leaves the model's domain (std::invalid_argument, std::domain_error or a std::runtime_error
  /// such as sim::RiccatiError or sim::OdeIntegrationError from RecordBasis): a run without the
  /// record then meets the same error. The last kFailuresKept failed scenarios are remembered and
  /// not recorded again. Two threads that
  /// miss the same scenario at once may both record it; the first to finish is kept, so a miss
  /// may briefly hold one record per thread beyond the budget.
  std::shared_ptr<const sim::BasisRecord> Find(const sim::Scenario& scenario);

  struct Statistics {
    std::uint64_t hits = 0;
    std::uint64_t misses = 0;         ///< Recorded because none was kept.
    std::uint64_t bypassed = 0;       ///< Too large for the budget: not recorded.
    std::uint64_t failed = 0;         ///< The recording failed.
    std::uint64_t failed_before = 0;  ///< Not recorded: the scenario's recording failed before.
    std::uint64_t evictions = 0;      ///< Dropped to make room.
    std::size_t records = 0;
    std::size_t bytes = 0;
    std::size_t capacity_bytes = 0;
  };
  Statistics statistics() const;

 private:
  const std::size_t capacity_bytes_;
  mutable std::mutex mutex_;
  /// Most recently used first.
  std::list<std::shared_ptr<const sim::BasisRecord>> records_;
  /// Keys whose recording failed, most recent first.
  std::list<sim::Scenario> failed_;
  Statistics statistics_;

  std::shared_ptr<const sim::BasisRecord> Failed(const sim::Scenario& key);
};

}  // namespace subfdc::experiment
