#include "server/log.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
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

namespace {

// Writes all of `text` to stderr (a failed write drops the rest, as std::cerr would).
void WriteAll(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(STDERR_FILENO, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

void LogEvent(const std::string& event, nlohmann::json fields) {
  nlohmann::json line = {{"ts", FormatTime(std::chrono::system_clock::now())}, {"event", event}};
  line.update(fields);
  std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  text += '\n';
  // Group commit: a line is appended whole under the lock, and the one thread writing takes
  // every line appended meanwhile with its next write, outside the lock. Under load one write
  // carries many lines and no thread waits for another's write to take its turn; alone, a line
  // is written before LogEvent returns, as before.
  static std::mutex mutex;
  static std::string pending;
  static bool writing = false;
  std::unique_lock<std::mutex> lock(mutex);
  pending += text;
  if (writing) return;
  writing = true;
  std::string batch;
  while (!pending.empty()) {
    batch.swap(pending);
    lock.unlock();
    WriteAll(batch);
    batch.clear();
    lock.lock();
  }
  writing = false;
}

}  // namespace subfdc::server
