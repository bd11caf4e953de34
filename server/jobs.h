#pragma once
// Jobs the server holds: runs and campaigns, their state machine (queued -> running ->
// succeeded | failed | cancelled), what they produced, and the store that keeps a bounded
// number of finished ones. Each job has its own mutex and a condition variable that streams
// wait on.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/campaign_json.h"
#include "experiment/campaign.h"
#include "experiment/run_experiment.h"

namespace subfdc::server {

enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
const char* ToString(JobState state);
inline bool IsFinal(JobState s) {
  return s != JobState::kQueued && s != JobState::kRunning;
}

using Clock = std::chrono::system_clock;

struct Job {
  Job(std::string id, std::string kind) : id(std::move(id)), kind(std::move(kind)) {}
  virtual ~Job() = default;

  const std::string id;
  const std::string kind;  ///< "run" or "campaign".
  std::atomic<bool> cancel{false};

  mutable std::mutex mutex;
  std::condition_variable changed;  ///< Notified on every new block and state change.
  JobState state = JobState::kQueued;
  Clock::time_point created_at = Clock::now();
  std::optional<Clock::time_point> started_at, finished_at;
  std::string error;
  std::map<std::string, std::vector<std::uint8_t>> plots;  ///< Rendered PNGs by file name.

  /// Estimated bytes held (for the retention limit); call with the mutex held.
  virtual std::size_t MemoryBytes() const = 0;
  /// The status document; call with the mutex held.
  virtual nlohmann::json StatusJson() const = 0;

 protected:
  nlohmann::json TimesJson() const;
  std::size_t PlotBytes() const;
};

struct RunJob : Job {
  RunJob(std::string id, experiment::RunRequest request);
  experiment::RunRequest request;
  nlohmann::json request_json;
  std::vector<std::string> group_names;
  std::size_t samples_total = 0;
  std::atomic<std::size_t> samples_done{0};
  std::vector<std::string> block_lines;  ///< Each block's JSON, serialized, in block order.
  std::optional<detect::Detection> detection;
  std::shared_ptr<const experiment::RunResult> result;  ///< Once succeeded.

  std::size_t MemoryBytes() const override;
  nlohmann::json StatusJson() const override;
  /// The last item of a block stream: {type: end, state, blocks, detection, record, error}.
  nlohmann::json StreamEndJson() const;
};

struct CampaignJob : Job {
  CampaignJob(std::string id, api::CampaignSpec spec, std::vector<experiment::PlannedRun> plan);
  api::CampaignSpec spec;
  nlohmann::json request_json;
  std::vector<experiment::PlannedRun> plan;  ///< Released when the campaign starts.
  std::size_t runs_total = 0;
  std::atomic<std::size_t> runs_done{0};
  std::shared_ptr<const experiment::CampaignResult> result;  ///< Once succeeded or cancelled.

  std::size_t MemoryBytes() const override;
  nlohmann::json StatusJson() const override;
};

/// Called on every state change (logging, metrics); `from` is "" for a new job, `to` "" for a
/// removed one.
using TransitionListener =
    std::function<void(const Job& job, const std::string& from, const std::string& to)>;

class JobStore {
 public:
  JobStore(std::size_t max_retained_jobs, std::size_t max_retained_bytes,
           TransitionListener listener);

  std::shared_ptr<RunJob> AddRun(experiment::RunRequest request);
  std::shared_ptr<CampaignJob> AddCampaign(api::CampaignSpec spec,
                                           std::vector<experiment::PlannedRun> plan);
  std::shared_ptr<Job> Find(const std::string& id) const;
  /// Newest first.
  std::vector<std::shared_ptr<Job>> List(const std::string& kind) const;
  /// Removes a job (finished ones only); false if absent or still active.
  bool Remove(const std::string& id);
  /// Forgets a job that was never queued (the pool refused it).
  void Discard(const std::string& id);

  /// Sets the state (and times), notifies waiters and the listener, and on a final state applies
  /// the retention limits.
  void Transition(Job& job, JobState to, const std::string& error = "");
  /// Transition only if the job is in state `from` (atomically); returns whether it was.
  bool TransitionFrom(Job& job, JobState from, JobState to, const std::string& error = "");
  /// Re-applies the retention limits (after a job grew, e.g. a cached plot).
  void Enforce();

  /// Asks every active job to stop.
  void CancelAll();
  std::size_t CountActive() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::vector<std::string> order_;  ///< Ids, oldest first.
  std::uint64_t next_run_ = 1, next_campaign_ = 1;
  std::size_t max_retained_jobs_;
  std::size_t max_retained_bytes_;
  TransitionListener listener_;
};

}  // namespace subfdc::server
