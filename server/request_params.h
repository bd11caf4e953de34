#pragma once
// The parts of a request line and headers the routes read themselves (httplib splits them):
// ids and figure names in paths, the format query parameter, and Last-Event-ID. Pure functions
// of the text, shared by the routes and the fuzz harness (tests/fuzz/fuzz_request_params.cpp).

#include <cstddef>
#include <optional>
#include <string_view>

namespace subfdc::server {

/// Longest id or figure name a path may carry.
inline constexpr std::size_t kMaxPathTokenLength = 64;

/// Whether `token` may name a job or an artifact: 1 to kMaxPathTokenLength characters from
/// [A-Za-z0-9_.-], not starting with '.' and without "..". So no token names a directory, a
/// parent or an absolute path, whatever storage a job is later kept in; the store issues ids
/// such as "r-12" and "c-3", and figures are names such as "trajectory.png".
bool IsSafePathToken(std::string_view token);

enum class ResponseFormat { kJson, kCsv, kBad };

/// ?format=csv|json decides; without it, an Accept header naming text/csv asks for CSV.
/// `format` is null when the parameter is absent.
ResponseFormat ParseResponseFormat(const std::string_view* format, std::string_view accept);

/// The block index after an SSE Last-Event-ID (our ids are block indices): nullopt when the
/// header is not a decimal index below 2^32 (the stream then starts at block 0).
std::optional<std::size_t> NextBlockAfterEventId(std::string_view last_event_id);

}  // namespace subfdc::server
