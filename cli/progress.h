#pragma once
// A progress line on stderr for work that takes over a second: silent for the first second,
// then "  1234/4402 runs (28.0 %), 3.1 s" rewritten in place at most five times a second.

#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

namespace subfdc::cli {

class ProgressLine {
 public:
  ProgressLine(std::ostream& out, std::string unit, bool enabled = true);
  ~ProgressLine();
  /// Thread-safe.
  void Update(std::size_t done, std::size_t total);

 private:
  std::ostream& out_;
  std::string unit_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool shown_ = false;
  std::mutex mutex_;
};

/// Options of experiment work (experiment::CampaignOptions, CalibrationOptions or
/// EvaluationOptions) on `threads` threads that report their progress to `progress`, which must
/// outlive the work.
template <typename Options>
Options ReportingTo(ProgressLine& progress, int threads) {
  Options options;
  options.threads = threads;
  options.on_progress = [&progress](std::size_t done, std::size_t total) {
    progress.Update(done, total);
  };
  return options;
}

}  // namespace subfdc::cli
