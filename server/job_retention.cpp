// Retention of finished jobs: the memory each is estimated to hold, and the eviction of the
// oldest finished ones beyond the count, byte and age limits.

#include <algorithm>

#include "server/jobs.h"
#include "server/log.h"

namespace subfdc::server {

std::size_t Job::PlotBytes() const {
  std::size_t bytes = 0;
  for (const auto& [name, png] : plots) bytes += png.size();
  return bytes;
}

std::size_t RunJob::MemoryBytes() const {
  std::size_t bytes = sizeof(RunJob) + PlotBytes() + request_body.size() + sealed_status.size();
  for (const auto& line : block_lines) bytes += line.size() + sizeof(std::string);
  if (result) {
    bytes += result->samples.capacity() * sizeof(sim::Sample) +
             result->blocks.capacity() * (sizeof(detect::BlockResult) + 256);
  }
  return bytes;
}

std::size_t CampaignJob::MemoryBytes() const {
  std::size_t bytes = sizeof(CampaignJob) + PlotBytes() + request_body.size() +
                      sealed_status.size() + records_json.size() + records_csv.size() +
                      residual_records_json.size() +
                      plan.capacity() * (sizeof(experiment::PlannedRun) + 512);
  if (result) bytes += result->runs.capacity() * (sizeof(experiment::CampaignRun) + 64);
  return bytes;
}

std::size_t CalibrationJob::MemoryBytes() const {
  // The in-memory calibration holds about as many doubles as its model has numbers (~20 bytes
  // of text each).
  std::size_t bytes =
      sizeof(CalibrationJob) + request_body.size() + sealed_status.size() + model_json.size();
  if (calibration) bytes += model_json.size() / 2;
  return bytes + judges->MemoryBytes();
}

std::size_t EvaluationJob::MemoryBytes() const {
  std::size_t bytes = sizeof(EvaluationJob) + request_body.size() + sealed_status.size() +
                      runs_json.size() + runs_csv.size();
  if (result) bytes += result->runs.capacity() * (sizeof(experiment::EvaluationRun) + 256);
  return bytes;
}

void JobStore::Enforce() {
  struct Removed {
    std::shared_ptr<Job> job;
    std::string state, reason;
  };
  std::vector<Removed> removed;
  const auto now = Clock::now();
  const auto max_age =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits_.max_age_s));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t finished = 0, bytes = 0;
    for (const auto& id : order_) {
      const auto& job = jobs_.at(id);
      std::lock_guard<std::mutex> job_lock(job->mutex);
      if (IsFinal(job->state)) {
        ++finished;
        bytes += job->MemoryBytes();
      }
    }
    // Oldest finished first; active jobs are never evicted. Ids are in creation order, so a job
    // that finished long ago can sit behind an old one still running: every job is looked at.
    for (auto it = order_.begin(); it != order_.end();) {
      const auto job = jobs_.at(*it);
      std::unique_lock<std::mutex> job_lock(job->mutex);
      const bool expired = job->finished_at && now - *job->finished_at > max_age;
      const char* reason = finished > limits_.max_jobs ? "count"
                           : bytes > limits_.max_bytes ? "bytes"
                           : expired                   ? "age"
                                                       : nullptr;
      if (!IsFinal(job->state) || !reason) {
        ++it;
        continue;
      }
      --finished;
      bytes -= std::min(bytes, job->MemoryBytes());
      removed.push_back({job, ToString(job->state), reason});
      job_lock.unlock();
      jobs_.erase(*it);
      it = order_.erase(it);
    }
  }
  for (const auto& r : removed) {
    Unstore(r.job->id);
    LogEvent("job_evicted", {{"id", r.job->id}, {"kind", r.job->kind}, {"reason", r.reason}});
    if (on_evicted_) on_evicted_(*r.job, r.reason);
    listener_(*r.job, r.state, "");
  }
}

}  // namespace subfdc::server
