#include "experiment/basis_cache.h"

#include <stdexcept>

#include "sim/ode_integrator.h"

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
        ++statistics_.failed;
        return nullptr;
      }
    }
  }
  try {
    key.Validate();  // Before SampleCount, which needs a valid sample time.
  } catch (const std::invalid_argument&) {
    return Failed(key);
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (sim::BasisRecordBytes(key) > capacity_bytes_ / 4) {
      ++statistics_.bypassed;
      return nullptr;
    }
    ++statistics_.misses;
  }
  std::shared_ptr<const sim::BasisRecord> record;
  // What RecordBasis documents; anything else is a bug and propagates.
  try {
    record = std::make_shared<const sim::BasisRecord>(sim::RecordBasis(key));
  } catch (const std::invalid_argument&) {
    return Failed(key);
  } catch (const std::domain_error&) {
    return Failed(key);
  } catch (const sim::OdeIntegrationError&) {
    return Failed(key);
  }
  const std::lock_guard<std::mutex> lock(mutex_);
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
  statistics_.records = records_.size();
  return record;
}

std::shared_ptr<const sim::BasisRecord> BasisCache::Failed(const sim::Scenario& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++statistics_.failed;
  failed_.push_front(key);
  if (failed_.size() > kFailuresKept) failed_.pop_back();
  return nullptr;
}

BasisCache::Statistics BasisCache::statistics() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Statistics out = statistics_;
  out.records = records_.size();
  return out;
}

}  // namespace subfdc::experiment
