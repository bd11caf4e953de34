// POST /v1/campaigns: the body through ParseJsonBody, api::ParseCampaignSpec and PlanCampaign
// with the server's default max_campaign_runs, as CreateCampaign does.

#include "api/campaign_json.h"
#include "tests/fuzz/harness.h"

namespace {
constexpr std::size_t kMaxCampaignRuns = 2500;  ///< ServerOptions::max_campaign_runs.
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace subfdc;
  const auto body = fuzz::ParseBody(data, size);
  if (!body) return 0;
  try {
    const api::CampaignSpec spec = api::ParseCampaignSpec(*body, kMaxCampaignRuns);
    const auto plan = api::PlanCampaign(spec, kMaxCampaignRuns);
    if (plan.size() > kMaxCampaignRuns) __builtin_trap();  // the bound the server relies on
    api::ToJson(spec).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const api::RequestError& e) {
    fuzz::ServeRequestError(e);
  }
  return 0;
}
