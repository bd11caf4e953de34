#include "server/auth.h"

#include <algorithm>
#include <cctype>

namespace subfdc::server {

bool TokensEqual(std::string_view expected, std::string_view presented) {
  const std::size_t n = std::max(expected.size(), presented.size());
  unsigned diff = expected.size() == presented.size() ? 0u : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    // Past the end of the shorter one, compare against 0: the loop length stays the longer one.
    const auto a = static_cast<unsigned char>(i < expected.size() ? expected[i] : 0);
    const auto b = static_cast<unsigned char>(i < presented.size() ? presented[i] : 0);
    diff |= static_cast<unsigned>(a ^ b);
  }
  return diff == 0u;
}

std::string_view BearerToken(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() <= kScheme.size()) return {};
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != kScheme[i]) return {};
  }
  std::string_view token = authorization.substr(kScheme.size());
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  return token;
}

bool NeedsToken(const AccessPolicy& policy, std::string_view method, std::string_view path) {
  if (policy.token.empty() || method == "OPTIONS") return false;
  if (method != "GET" && method != "HEAD") return true;
  // The page and its files hold no data, and must load before the page can ask for the token.
  const bool page = path == "/" || path == "/docs" || path.starts_with("/ui/");
  return policy.protect_reads && path != "/healthz" && path != "/readyz" && !page;
}

std::string AllowedOrigin(const AccessPolicy& policy, std::string_view origin) {
  for (const auto& allowed : policy.cors_origins) {
    if (allowed == "*") return "*";
    if (!origin.empty() && allowed == origin) return allowed;
  }
  return {};
}

}  // namespace subfdc::server
