// The job store: ids, adding, finding, listing and removing jobs, their state transitions
// (written to the database before anyone sees them), restoring them at start-up.

#include <algorithm>
#include <set>

#include "server/job_rows.h"
#include "server/jobs.h"
#include "server/log.h"

namespace subfdc::server {

namespace {

// The number after the prefix ("r-", "c-", "cal-", "ev-"; 0 for any other id).
std::uint64_t IdNumber(const std::string& id) {
  const std::size_t dash = id.find('-');
  if (dash == std::string::npos || dash + 1 >= id.size()) return 0;
  std::uint64_t n = 0;
  for (std::size_t i = dash + 1; i < id.size(); ++i) {
    if (id[i] < '0' || id[i] > '9') return 0;
    n = n * 10 + static_cast<std::uint64_t>(id[i] - '0');
  }
  return n;
}

}  // namespace

JobStore::JobStore(RetentionLimits limits, TransitionListener listener, JobDatabase* database,
                   EvictionListener on_evicted)
    : limits_(limits),
      listener_(std::move(listener)),
      database_(database),
      on_evicted_(std::move(on_evicted)) {}

int JobStore::Restore() {
  if (!database_) return 0;
  const int interrupted =
      database_->FailUnfinished("interrupted by restart", EpochMicros(Clock::now()));
  const std::vector<StoredJob> rows = database_->LoadAll();
  std::set<std::string> ids;
  for (const auto& row : rows) ids.insert(row.id);
  if (const int orphans = database_->RemoveOrphanArtifacts(ids)) {
    LogEvent("orphan_artifacts_removed", {{"folders", orphans}});
  }
  for (const auto& row : rows) {
    std::shared_ptr<Job> job;
    try {
      job = RestoredJob(row);
    } catch (const std::exception& e) {
      // Left in the database untouched (a newer server may read it); said in the log.
      LogEvent("job_not_restored", {{"id", row.id}, {"kind", row.kind}, {"why", e.what()}});
    }
    std::lock_guard<std::mutex> lock(mutex_);
    auto& next = row.kind == "campaign"      ? next_campaign_
                 : row.kind == "calibration" ? next_calibration_
                 : row.kind == "evaluation"  ? next_evaluation_
                                             : next_run_;
    next = std::max(next, IdNumber(row.id) + 1);
    if (!job) continue;
    jobs_[job->id] = job;
    order_.push_back(job->id);
  }
  std::vector<std::shared_ptr<Job>> restored;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& id : order_) restored.push_back(jobs_.at(id));
  }
  for (const auto& job : restored) {
    std::string state;
    {
      std::lock_guard<std::mutex> job_lock(job->mutex);
      state = ToString(job->state);
    }
    listener_(*job, "", state);
  }
  Enforce();
  return interrupted;
}

void JobStore::Persist(const Job& job) {
  if (!database_) return;
  StoredJob row = job.ToStored();
  database_->Save(row);
}

void JobStore::PersistOrLog(const Job& job) {
  try {
    Persist(job);
  } catch (const StorageError& e) {
    LogEvent("storage_error", {{"id", job.id}, {"what", e.what()}});
  }
}

void JobStore::Insert(const std::shared_ptr<Job>& job) {
  {
    std::lock_guard<std::mutex> job_lock(job->mutex);
    Persist(*job);  // stored before the client hears of it
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_[job->id] = job;
    order_.push_back(job->id);
  }
  listener_(*job, "", "queued");
}

void JobStore::Unstore(const std::string& id) {
  if (!database_) return;
  try {
    database_->Delete(id);
  } catch (const StorageError& e) {
    LogEvent("storage_error", {{"id", id}, {"what", e.what()}});
  }
}

std::shared_ptr<RunJob> JobStore::AddRun(experiment::RunRequest request, std::string body) {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = "r-" + std::to_string(next_run_++);
  }
  auto job = std::make_shared<RunJob>(id, std::move(request), std::move(body));
  Insert(job);
  return job;
}

std::shared_ptr<CampaignJob> JobStore::AddCampaign(api::CampaignSpec spec,
                                                   std::vector<experiment::PlannedRun> plan,
                                                   std::string body) {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = "c-" + std::to_string(next_campaign_++);
  }
  auto job = std::make_shared<CampaignJob>(id, std::move(spec), std::move(plan), std::move(body));
  Insert(job);
  return job;
}

std::shared_ptr<CalibrationJob> JobStore::AddCalibration(api::CalibrationRequest request,
                                                         std::string body) {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = "cal-" + std::to_string(next_calibration_++);
  }
  auto job = std::make_shared<CalibrationJob>(id, std::move(request), std::move(body));
  Insert(job);
  return job;
}

std::shared_ptr<EvaluationJob> JobStore::AddEvaluation(
    api::EvaluationRequest request, std::shared_ptr<const experiment::Calibration> calibration,
    std::string body) {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = "ev-" + std::to_string(next_evaluation_++);
  }
  auto job = std::make_shared<EvaluationJob>(id, std::move(request), std::move(body));
  job->calibration = std::move(calibration);
  Insert(job);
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
  Unstore(id);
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
  Unstore(id);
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
    if (IsFinal(to)) {
      job.SealResults();
      job.sealed_status = DumpJson(job.StatusJson());
    }
    PersistOrLog(job);
  }
  job.changed.notify_all();
  listener_(job, from, ToString(to));
  if (IsFinal(to)) Enforce();
  return true;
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
