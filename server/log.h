#pragma once
// Structured logs: one JSON object per line on stderr, for every request and every job state
// change. Lines from different threads never interleave, and keep the order they were logged in.

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

namespace subfdc::server {

/// Writes {"ts": now, "event": event, ...fields} as one line.
void LogEvent(const std::string& event, nlohmann::json fields);

/// RFC 3339 UTC with milliseconds: 2026-12-12T15:04:05.123Z.
std::string FormatTime(std::chrono::system_clock::time_point t);

}  // namespace subfdc::server
