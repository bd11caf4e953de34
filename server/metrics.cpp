#include "server/metrics.h"

#include <prometheus/text_serializer.h>

#include <algorithm>

namespace subfdc::server {

Metrics::Metrics() : registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("subfdc_http_requests_total")
                   .Help("HTTP requests by method, route and status")
                   .Register(*registry_);
  request_seconds_ = &prometheus::BuildHistogram()
                          .Name("subfdc_http_request_duration_seconds")
                          .Help("Time to answer a request (streams: until the stream ends)")
                          .Register(*registry_);
  jobs_ = &prometheus::BuildGauge()
               .Name("subfdc_jobs")
               .Help("Jobs retained by the server, by kind and state")
               .Register(*registry_);
  evictions_ = &prometheus::BuildCounter()
                    .Name("subfdc_jobs_evicted_total")
                    .Help("Finished jobs removed by a retention limit, by kind and limit")
                    .Register(*registry_);
  interrupted_ = &prometheus::BuildCounter()
                      .Name("subfdc_jobs_interrupted_total")
                      .Help("Jobs queued or running when the last server stopped, now failed")
                      .Register(*registry_)
                      .Add({});
  run_seconds_ = &prometheus::BuildHistogram()
                      .Name("subfdc_run_duration_seconds")
                      .Help("Wall time of finished runs and campaigns")
                      .Register(*registry_)
                      .Add({}, prometheus::Histogram::BucketBoundaries{0.1, 0.25, 0.5, 1, 2.5, 5,
                                                                       10, 30, 60, 300, 1800});
  queue_length_ = &prometheus::BuildGauge()
                       .Name("subfdc_queue_length")
                       .Help("Jobs waiting for a worker")
                       .Register(*registry_)
                       .Add({});
  open_streams_ = &prometheus::BuildGauge()
                       .Name("subfdc_open_streams")
                       .Help("Block streams open now")
                       .Register(*registry_)
                       .Add({});
  connections_closed_ = &prometheus::BuildCounter()
                             .Name("subfdc_connections_closed_total")
                             .Help("Connections the server closed or refused, by reason")
                             .Register(*registry_);
  open_connections_ = &prometheus::BuildGauge()
                           .Name("subfdc_connections_open")
                           .Help("Client connections open now")
                           .Register(*registry_)
                           .Add({});
  basis_lookups_ =
      &prometheus::BuildCounter()
           .Name("subfdc_basis_cache_lookups_total")
           .Help(
               "Runs that looked up their basis run in the cache, by result (hit, "
               "miss: recorded, bypassed: too large to keep, failed: the scenario's basis "
               "fails or failed before)")
           .Register(*registry_);
  basis_evictions_ = &prometheus::BuildCounter()
                          .Name("subfdc_basis_cache_evictions_total")
                          .Help("Recorded basis runs dropped to stay within the cache's budget")
                          .Register(*registry_)
                          .Add({});
  basis_records_ = &prometheus::BuildGauge()
                        .Name("subfdc_basis_cache_records")
                        .Help("Recorded basis runs kept now")
                        .Register(*registry_)
                        .Add({});
  basis_bytes_ = &prometheus::BuildGauge()
                      .Name("subfdc_basis_cache_bytes")
                      .Help("Memory of the recorded basis runs kept now")
                      .Register(*registry_)
                      .Add({});
}

void Metrics::CountRequest(const std::string& method, const std::string& route, int status,
                           double seconds) {
  requests_->Add({{"method", method}, {"route", route}, {"status", std::to_string(status)}})
      .Increment();
  request_seconds_
      ->Add({{"route", route}},
            prometheus::Histogram::BucketBoundaries{0.001, 0.005, 0.01, 0.05, 0.1, 0.5, 1, 5, 30})
      .Observe(seconds);
}

void Metrics::JobTransition(const std::string& kind, const std::string& from,
                            const std::string& to) {
  if (!from.empty()) jobs_->Add({{"kind", kind}, {"state", from}}).Decrement();
  if (!to.empty()) jobs_->Add({{"kind", kind}, {"state", to}}).Increment();
}

void Metrics::CountEviction(const std::string& kind, const std::string& reason) {
  evictions_->Add({{"kind", kind}, {"reason", reason}}).Increment();
}

void Metrics::CountInterrupted(double n) {
  interrupted_->Increment(n);
}

void Metrics::ObserveRunSeconds(double seconds) {
  run_seconds_->Observe(seconds);
}
void Metrics::SetQueueLength(double n) {
  queue_length_->Set(n);
}
void Metrics::SetOpenStreams(double n) {
  open_streams_->Set(n);
}

void Metrics::CountConnectionClosed(const std::string& reason) {
  connections_closed_->Add({{"reason", reason}}).Increment();
}
void Metrics::SetOpenConnections(double n) {
  open_connections_->Set(n);
}

void Metrics::ObserveBasisCache(const experiment::BasisCache& cache) {
  // Read under the lock, so that two scrapes at once advance the counters in order.
  const std::lock_guard<std::mutex> lock(basis_mutex_);
  const experiment::BasisCache::Statistics now = cache.statistics();
  const auto advance = [](prometheus::Counter& counter, std::uint64_t to, std::uint64_t& seen) {
    if (to > seen) counter.Increment(static_cast<double>(to - seen));
    seen = std::max(seen, to);
  };
  advance(basis_lookups_->Add({{"result", "hit"}}), now.hits, basis_seen_.hits);
  advance(basis_lookups_->Add({{"result", "miss"}}), now.misses, basis_seen_.misses);
  advance(basis_lookups_->Add({{"result", "bypassed"}}), now.bypassed, basis_seen_.bypassed);
  advance(basis_lookups_->Add({{"result", "failed"}}), now.failed + now.failed_before,
          basis_seen_.failed);
  advance(*basis_evictions_, now.evictions, basis_seen_.evictions);
  basis_records_->Set(static_cast<double>(now.records));
  basis_bytes_->Set(static_cast<double>(now.bytes));
}

std::string Metrics::Serialize() const {
  return prometheus::TextSerializer().Serialize(registry_->Collect());
}

}  // namespace subfdc::server
