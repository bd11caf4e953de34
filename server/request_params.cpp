#include "server/request_params.h"

#include <charconv>
#include <cstdint>

namespace subfdc::server {

bool IsSafePathToken(std::string_view token) {
  if (token.empty() || token.size() > kMaxPathTokenLength || token.front() == '.') return false;
  if (token.find("..") != std::string_view::npos) return false;
  for (const char c : token) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

ResponseFormat ParseResponseFormat(const std::string_view* format, std::string_view accept) {
  if (format) {
    if (*format == "csv") return ResponseFormat::kCsv;
    if (*format == "json") return ResponseFormat::kJson;
    return ResponseFormat::kBad;
  }
  return accept.find("text/csv") != std::string_view::npos ? ResponseFormat::kCsv
                                                           : ResponseFormat::kJson;
}

std::optional<std::size_t> NextBlockAfterEventId(std::string_view last_event_id) {
  // from_chars takes no sign, no spaces and no trailing text, unlike std::stoul ("-1" wraps).
  if (last_event_id.empty() || last_event_id.size() > 10) return std::nullopt;
  std::uint64_t index = 0;
  const char* end = last_event_id.data() + last_event_id.size();
  const auto [ptr, ec] = std::from_chars(last_event_id.data(), end, index);
  if (ec != std::errc() || ptr != end || index >= (std::uint64_t{1} << 32)) return std::nullopt;
  return static_cast<std::size_t>(index + 1);
}

}  // namespace subfdc::server
