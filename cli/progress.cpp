#include "cli/progress.h"

#include <cstdio>

namespace subfdc::cli {

ProgressLine::ProgressLine(std::ostream& out, std::string unit, bool enabled)
    : out_(out),
      unit_(std::move(unit)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() {
  if (shown_) out_ << '\n' << std::flush;
}

void ProgressLine::Update(std::size_t done, std::size_t total) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0 || (now - last_ < std::chrono::milliseconds(200) && done < total)) return;
  last_ = now;
  shown_ = true;
  char line[128];
  std::snprintf(line, sizeof line, "\r  %zu/%zu %s (%.1f %%), %.1f s", done, total, unit_.c_str(),
                total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
                elapsed);
  out_ << line << std::flush;
}

}  // namespace subfdc::cli
