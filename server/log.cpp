#include "server/log.h"

#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>

namespace subfdc::server {

std::string FormatTime(std::chrono::system_clock::time_point t) {
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[96];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(ms % 1000));
  return text;
}

void LogEvent(const std::string& event, nlohmann::json fields) {
  nlohmann::json line = {{"ts", FormatTime(std::chrono::system_clock::now())}, {"event", event}};
  line.update(fields);
  std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  text += '\n';
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  // One write per line: std::cerr is unit-buffered, so `<< text << '\n'` would be two.
  std::cerr.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace subfdc::server
