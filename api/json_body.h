#pragma once
// Reading a request body as JSON with bounds on its shape, checked while it is parsed and before
// any field is read: nesting depth, string length (values and keys) and array length. Together
// with the server's body size limit they bound the memory and time a hostile document can cost.
// The server (ReadJsonBody) and the fuzz harnesses call the same function.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "api/monitor_json.h"

namespace subfdc::api {

/// Deepest nesting of objects and arrays a request may have; the deepest document the API
/// defines (a campaign's base run request with its noise variables) has 6 levels.
inline constexpr std::size_t kMaxJsonDepth = 32;
/// Longest string (value or key) in bytes; names are at most kMaxNameLength.
inline constexpr std::size_t kMaxJsonStringBytes = 4096;
/// Longest array: the monitor's rows (kMaxMonitorRows) are the longest the API defines.
inline constexpr std::size_t kMaxJsonArrayItems = kMaxMonitorRows;

/// A body that is not JSON, holds a number no double can hold (1e999), or breaks one of the
/// bounds above (HTTP 400). The message says which, and where for a bound.
class JsonBodyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses `text` as one JSON document within the bounds. JSON has no NaN or infinity, and
/// numbers beyond the double range are rejected, so every number in the result is finite.
/// Throws JsonBodyError.
nlohmann::json ParseJsonBody(std::string_view text);

}  // namespace subfdc::api
