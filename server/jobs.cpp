#include "server/jobs.h"

#include <algorithm>

#include "api/results_json.h"
#include "api/run_request_json.h"
#include "server/log.h"

namespace subfdc::server {

using nlohmann::json;

const char* ToString(JobState state) {
  switch (state) {
    case JobState::kQueued:
      return "queued";
    case JobState::kRunning:
      return "running";
    case JobState::kSucceeded:
      return "succeeded";
    case JobState::kFailed:
      return "failed";
    case JobState::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

namespace {

json OptionalTime(const std::optional<Clock::time_point>& t) {
  return t ? json(FormatTime(*t)) : json(nullptr);
}

double Fraction(std::size_t done, std::size_t total) {
  return total == 0 ? 0.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
}

}  // namespace

json Job::TimesJson() const {
  return {{"created_at", FormatTime(created_at)},
          {"started_at", OptionalTime(started_at)},
          {"finished_at", OptionalTime(finished_at)}};
}

std::size_t Job::PlotBytes() const {
  std::size_t bytes = 0;
  for (const auto& [name, png] : plots) bytes += png.size();
  return bytes;
}

RunJob::RunJob(std::string id, experiment::RunRequest r)
    : Job(std::move(id), "run"),
      request(std::move(r)),
      request_json(api::ToJson(request)),
      group_names(api::GroupNames(request.detector)),
      samples_total(request.scenario.SampleCount()) {}

std::size_t RunJob::MemoryBytes() const {
  std::size_t bytes = sizeof(RunJob) + PlotBytes();
  for (const auto& line : block_lines) bytes += line.size() + sizeof(std::string);
  if (result) {
    bytes += result->samples.capacity() * sizeof(sim::Sample) +
             result->blocks.capacity() * (sizeof(detect::BlockResult) + 256);
  }
  return bytes;
}

json RunJob::StatusJson() const {
  const std::string self = "/v1/runs/" + id;
  return {{"id", id},
          {"state", ToString(state)},
          {"times", TimesJson()},
          {"progress",
           {{"samples_done", samples_done.load()},
            {"samples_total", samples_total},
            {"blocks", block_lines.size()},
            {"fraction", Fraction(samples_done.load(), samples_total)}}},
          {"request", request_json},
          {"summary", result ? api::RunSummaryToJson(*result, request.detector) : json(nullptr)},
          {"error", error.empty() ? json(nullptr) : json(error)},
          {"links",
           {{"self", self},
            {"blocks", self + "/blocks"},
            {"samples", self + "/samples"},
            {"trajectory", self + "/plots/trajectory.png"},
            {"statistics", self + "/plots/statistics.png"},
            {"timeseries", self + "/plots/timeseries.png"}}}};
}

json RunJob::StreamEndJson() const {
  return {{"type", "end"},
          {"state", ToString(state)},
          {"blocks", block_lines.size()},
          {"detection", api::DetectionToJson(detection, group_names)},
          {"record", result ? api::RecordToJson(result->record) : json(nullptr)},
          {"error", error.empty() ? json(nullptr) : json(error)}};
}

CampaignJob::CampaignJob(std::string id, api::CampaignSpec s, std::vector<experiment::PlannedRun> p)
    : Job(std::move(id), "campaign"),
      spec(std::move(s)),
      request_json(api::ToJson(spec)),
      plan(std::move(p)),
      runs_total(plan.size()) {}

std::size_t CampaignJob::MemoryBytes() const {
  std::size_t bytes =
      sizeof(CampaignJob) + PlotBytes() + plan.capacity() * (sizeof(experiment::PlannedRun) + 512);
  if (result) bytes += result->runs.capacity() * (sizeof(experiment::CampaignRun) + 64);
  return bytes;
}

json CampaignJob::StatusJson() const {
  const std::string self = "/v1/campaigns/" + id;
  json links = {{"self", self}, {"records", self + "/records"}, {"summary", self + "/summary"}};
  if (spec.kind.index() == 0) links["plot"] = self + "/plots/sweep.png";
  if (spec.kind.index() == 1) links["plot"] = self + "/plots/study.png";
  return {{"id", id},
          {"kind", api::CampaignKindName(spec.kind)},
          {"state", ToString(state)},
          {"times", TimesJson()},
          {"progress",
           {{"runs_done", runs_done.load()},
            {"runs_total", runs_total},
            {"fraction", Fraction(runs_done.load(), runs_total)}}},
          {"request", request_json},
          {"summary", result && state == JobState::kSucceeded
                          ? api::CampaignSummaryToJson(result->summary)
                          : json(nullptr)},
          {"error", error.empty() ? json(nullptr) : json(error)},
          {"links", links}};
}

JobStore::JobStore(std::size_t max_retained_jobs, std::size_t max_retained_bytes,
                   TransitionListener listener)
    : max_retained_jobs_(max_retained_jobs),
      max_retained_bytes_(max_retained_bytes),
      listener_(std::move(listener)) {}

std::shared_ptr<RunJob> JobStore::AddRun(experiment::RunRequest request) {
  std::shared_ptr<RunJob> job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job = std::make_shared<RunJob>("r-" + std::to_string(next_run_++), std::move(request));
    jobs_[job->id] = job;
    order_.push_back(job->id);
  }
  listener_(*job, "", "queued");
  return job;
}

std::shared_ptr<CampaignJob> JobStore::AddCampaign(api::CampaignSpec spec,
                                                   std::vector<experiment::PlannedRun> plan) {
  std::shared_ptr<CampaignJob> job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job = std::make_shared<CampaignJob>("c-" + std::to_string(next_campaign_++), std::move(spec),
                                        std::move(plan));
    jobs_[job->id] = job;
    order_.push_back(job->id);
  }
  listener_(*job, "", "queued");
  return job;
}

std::shared_ptr<Job> JobStore::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<Job>> JobStore::List(const std::string& kind) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<Job>> out;
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    const auto& job = jobs_.at(*it);
    if (job->kind == kind) out.push_back(job);
  }
  return out;
}

bool JobStore::Remove(const std::string& id) {
  std::shared_ptr<Job> job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return false;
    {
      std::lock_guard<std::mutex> job_lock(it->second->mutex);
      if (!IsFinal(it->second->state)) return false;
    }
    job = it->second;
    jobs_.erase(it);
    order_.erase(std::remove(order_.begin(), order_.end(), id), order_.end());
  }
  std::string state;
  {
    std::lock_guard<std::mutex> job_lock(job->mutex);
    state = ToString(job->state);
  }
  listener_(*job, state, "");
  return true;
}

void JobStore::Discard(const std::string& id) {
  std::shared_ptr<Job> job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return;
    job = it->second;
    jobs_.erase(it);
    order_.erase(std::remove(order_.begin(), order_.end(), id), order_.end());
  }
  listener_(*job, "queued", "");
}

void JobStore::Transition(Job& job, JobState to, const std::string& error) {
  JobState from;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    from = job.state;
  }
  TransitionFrom(job, from, to, error);
}

bool JobStore::TransitionFrom(Job& job, JobState expected, JobState to, const std::string& error) {
  std::string from;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (job.state != expected) return false;
    from = ToString(job.state);
    job.state = to;
    if (to == JobState::kRunning) job.started_at = Clock::now();
    if (IsFinal(to)) job.finished_at = Clock::now();
    if (!error.empty()) job.error = error;
  }
  job.changed.notify_all();
  listener_(job, from, ToString(to));
  if (IsFinal(to)) Enforce();
  return true;
}

void JobStore::Enforce() {
  std::vector<std::pair<std::shared_ptr<Job>, std::string>> removed;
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
    // Oldest finished first; active jobs are never evicted.
    for (auto it = order_.begin();
         it != order_.end() && (finished > max_retained_jobs_ || bytes > max_retained_bytes_);) {
      const auto job = jobs_.at(*it);
      std::unique_lock<std::mutex> job_lock(job->mutex);
      if (!IsFinal(job->state)) {
        ++it;
        continue;
      }
      --finished;
      bytes -= std::min(bytes, job->MemoryBytes());
      removed.emplace_back(job, ToString(job->state));
      job_lock.unlock();
      jobs_.erase(*it);
      it = order_.erase(it);
    }
  }
  for (const auto& [job, state] : removed) {
    LogEvent("job_evicted", {{"id", job->id}, {"kind", job->kind}});
    listener_(*job, state, "");
  }
}

void JobStore::CancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, job] : jobs_) {
    job->cancel = true;
    job->changed.notify_all();
  }
}

std::size_t JobStore::CountActive() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, job] : jobs_) {
    std::lock_guard<std::mutex> job_lock(job->mutex);
    if (!IsFinal(job->state)) ++n;
  }
  return n;
}

}  // namespace subfdc::server
