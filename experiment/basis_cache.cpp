#include "experiment/basis_cache.h"

#include <algorithm>
#include <stdexcept>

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
    for (const auto& failed : failed_) {
      if (failed == key) {
        ++statistics_.failed_before;
        return nullptr;
      }
    }
  }
  try {
    key.Validate();  // Before SampleCount, which needs a valid sample time.
  } catch (const std::invalid_argument&) {
    return Failed(key);
  }
  if (sim::BasisRecordBytes(key) > capacity_bytes_ / 4) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++statistics_.bypassed;
    return nullptr;
  }
  std::shared_ptr<const sim::BasisRecord> record;
  // What a run's simulation throws for a scenario (RecordBasis: a rejected scenario, an
  // autopilot design that fails, a basis that leaves the model's domain); any other logic error
  // is a bug and propagates, as does std::bad_alloc.
  try {
    record = std::make_shared<const sim::BasisRecord>(sim::RecordBasis(key));
  } catch (const std::invalid_argument&) {
    return Failed(key);
  } catch (const std::domain_error&) {
    return Failed(key);
  } catch (const std::runtime_error&) {  // sim::OdeIntegrationError, sim::RiccatiError, ...
    return Failed(key);
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  ++statistics_.misses;
  for (auto it = records_.begin(); it != records_.end(); ++it) {
    if ((*it)->scenario == key) {  // Another thread recorded it meanwhile.
      records_.splice(records_.begin(), records_, it);
      return records_.front();
    }
  }
  while (!records_.empty() && statistics_.bytes + record->bytes() > capacity_bytes_) {
    statistics_.bytes -= records_.back()->bytes();
    records_.pop_back();
    ++statistics_.evictions;
  }
  records_.push_front(record);
  statistics_.bytes += record->bytes();
  return record;
}

std::shared_ptr<const sim::BasisRecord> BasisCache::Failed(const sim::Scenario& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++statistics_.failed;
  if (std::find(failed_.begin(), failed_.end(), key) == failed_.end()) {
    failed_.push_front(key);
    if (failed_.size() > kFailuresKept) failed_.pop_back();
  }
  return nullptr;
}

BasisCache::Statistics BasisCache::statistics() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Statistics out = statistics_;
  out.records = records_.size();
  return out;
}

}  // namespace subfdc::experiment
