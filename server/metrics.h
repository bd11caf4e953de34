#pragma once
// Prometheus metrics of the service (prometheus-cpp core; /metrics serializes them as text).
// Route labels are the route patterns (/v1/runs/{id}), never raw paths, so label sets stay few.

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <memory>
#include <mutex>
#include <string>

#include "experiment/basis_cache.h"

namespace subfdc::server {

class Metrics {
 public:
  Metrics();

  void CountRequest(const std::string& method, const std::string& route, int status,
                    double seconds);
  /// Moves one job of `kind` ("run", "campaign", "monitor") from state `from` ("" for a new one)
  /// to `to` ("" when it is removed).
  void JobTransition(const std::string& kind, const std::string& from, const std::string& to);
  /// A finished job removed by a retention limit ("count", "bytes", "age").
  void CountEviction(const std::string& kind, const std::string& reason);
  /// Jobs found queued or running at start and marked failed.
  void CountInterrupted(double n);
  void ObserveRunSeconds(double seconds);
  void SetQueueLength(double n);
  void SetOpenStreams(double n);
  /// A connection the server closed, and why: header_timeout, keep_alive_idle, body_too_slow,
  /// early_answer (answered before its body was read), header_too_large, evicted (its place went
  /// to a new connection), refused_client_limit, refused_total_limit.
  void CountConnectionClosed(const std::string& reason);
  void SetOpenConnections(double n);
  /// The basis cache's counts as of now (its lookups by result, evictions, records and bytes).
  void ObserveBasisCache(const experiment::BasisCache& cache);

  /// The text exposition format.
  std::string Serialize() const;

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* request_seconds_;
  prometheus::Family<prometheus::Gauge>* jobs_;
  prometheus::Family<prometheus::Counter>* evictions_;
  prometheus::Counter* interrupted_;
  prometheus::Histogram* run_seconds_;
  prometheus::Gauge* queue_length_;
  prometheus::Gauge* open_streams_;
  prometheus::Family<prometheus::Counter>* connections_closed_;
  prometheus::Gauge* open_connections_;
  prometheus::Family<prometheus::Counter>* basis_lookups_;
  prometheus::Counter* basis_evictions_;
  prometheus::Gauge* basis_records_;
  prometheus::Gauge* basis_bytes_;
  std::mutex basis_mutex_;
  experiment::BasisCache::Statistics basis_seen_;  ///< What the counters hold.
};

}  // namespace subfdc::server
