#include "experiment/basis_cache.h"

#include <exception>

namespace subfdc::experiment {

BasisCache::BasisCache(std::size_t capacity_bytes) : capacity_bytes_(capacity_bytes) {
  statistics_.capacity_bytes = capacity_bytes;
}

std::shared_ptr<const sim::BasisRecord> BasisCache::Find(const sim::Scenario& scenario) {
  const sim::Scenario key = sim::BasisScenario(scenario);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = records_.begin(); it != records_.end(); ++it) {
      if ((*it)->scenario == key) {
        records_.splice(records_.begin(), records_, it);
        ++statistics_.hits;
        return records_.front();
      }
    }
    if (sim::BasisRecordBytes(key) > capacity_bytes_ / 4) {
      ++statistics_.bypassed;
      return nullptr;
    }
    ++statistics_.misses;
  }
  std::shared_ptr<const sim::BasisRecord> record;
  try {
    record = std::make_shared<const sim::BasisRecord>(sim::RecordBasis(key));
  } catch (const std::exception&) {
    return nullptr;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& kept : records_) {
    if (kept->scenario == key) return kept;
  }
  while (!records_.empty() && statistics_.bytes + record->bytes() > capacity_bytes_) {
    statistics_.bytes -= records_.back()->bytes();
    records_.pop_back();
    ++statistics_.evictions;
  }
  records_.push_front(record);
  statistics_.bytes += record->bytes();
  statistics_.records = records_.size();
  return record;
}

BasisCache::Statistics BasisCache::statistics() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Statistics out = statistics_;
  out.records = records_.size();
  return out;
}

}  // namespace subfdc::experiment
