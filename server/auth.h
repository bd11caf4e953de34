#pragma once
// Access control: which requests need the bearer token, the constant-time token comparison, and
// the CORS origin a response may name. The token itself is never logged nor echoed in a body.

#include <string>
#include <string_view>
#include <vector>

namespace subfdc::server {

struct AccessPolicy {
  std::string token;           ///< Empty: no token configured, every request is allowed.
  bool protect_reads = false;  ///< GET/HEAD need the token too (but the probes and the page).
  /// Allowed CORS origins; "*" allows any. Empty: no Access-Control-Allow-Origin at all.
  std::vector<std::string> cors_origins;

  bool operator==(const AccessPolicy&) const = default;
};

/// Whether `presented` equals `expected`, in time that depends only on the longer length: the
/// loop visits every byte of both and never exits early, so a timing probe learns nothing of
/// the token's content.
bool TokensEqual(std::string_view expected, std::string_view presented);

/// The token of an `Authorization: Bearer <token>` header value, or "" when it is not one
/// (scheme compared case-insensitively, RFC 6750).
std::string_view BearerToken(std::string_view authorization);

/// Whether a request with `method` on `path` must carry the token under `policy`: everything
/// that creates, changes or deletes (any method but GET, HEAD, OPTIONS), and with protect_reads
/// every read but the probes and the browser page's files (/, /docs, /ui/...). CORS preflights
/// (OPTIONS) never need it: browsers send no credentials with them.
bool NeedsToken(const AccessPolicy& policy, std::string_view method, std::string_view path);

/// The Access-Control-Allow-Origin value for a request from `origin` ("" when the request had
/// no Origin), or "" when none may be sent.
std::string AllowedOrigin(const AccessPolicy& policy, std::string_view origin);

}  // namespace subfdc::server
