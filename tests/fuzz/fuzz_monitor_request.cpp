// POST /v1/monitor: the body through ParseJsonBody and api::ParseMonitorRequest (which includes
// detect::DetectorConfig::Validate), as Monitor does before it queues the computation.

#include "api/monitor_json.h"
#include "tests/fuzz/harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace subfdc;
  const auto body = fuzz::ParseBody(data, size);
  if (!body) return 0;
  try {
    const api::MonitorRequest request = api::ParseMonitorRequest(*body);
    // The matrices the detector will read: the shape the parser promises, finite values.
    if (request.basis.cols() != static_cast<Eigen::Index>(request.columns.size()) ||
        request.real.cols() != request.basis.cols() || !request.basis.allFinite() ||
        !request.real.allFinite() || !request.t_s.allFinite()) {
      __builtin_trap();
    }
  } catch (const api::RequestError& e) {
    fuzz::ServeRequestError(e);
  }
  return 0;
}
