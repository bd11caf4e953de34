// POST /v1/runs: the body through ParseJsonBody and api::ParseRunRequest, as CreateRun does; an
// accepted request must spell itself out (ToJson) and read back (ParseRunRequest) without error.

#include "api/run_request_json.h"
#include "tests/fuzz/harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace subfdc;
  const auto body = fuzz::ParseBody(data, size);
  if (!body) return 0;
  try {
    const experiment::RunRequest request = api::ParseRunRequest(*body);
    const nlohmann::json doc = api::ToJson(request);
    doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    api::ParseRunRequest(doc);  // a document ToJson wrote is always accepted
  } catch (const api::RequestError& e) {
    fuzz::ServeRequestError(e);
  }
  return 0;
}
