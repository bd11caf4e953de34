#include "server/jobs.h"

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

#include "api/results_json.h"
#include "api/run_request_json.h"
#include "experiment/campaign_table.h"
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

std::int64_t Micros(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count();
}

std::optional<std::int64_t> Micros(const std::optional<Clock::time_point>& t) {
  return t ? std::optional<std::int64_t>(Micros(*t)) : std::nullopt;
}

Clock::time_point TimeOf(std::int64_t micros) {
  return Clock::time_point(
      std::chrono::duration_cast<Clock::duration>(std::chrono::microseconds(micros)));
}

std::optional<Clock::time_point> TimeOf(const std::optional<std::int64_t>& micros) {
  return micros ? std::optional<Clock::time_point>(TimeOf(*micros)) : std::nullopt;
}

JobState StateNamed(const std::string& name) {
  for (const JobState s : {JobState::kQueued, JobState::kRunning, JobState::kSucceeded,
                           JobState::kFailed, JobState::kCancelled}) {
    if (name == ToString(s)) return s;
  }
  throw std::invalid_argument("unknown job state '" + name + "'");
}

double Fraction(std::size_t done, std::size_t total) {
  return total == 0 ? 0.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
}

// {"<unit>_done", "<unit>_total", "fraction"} of a job that counts runs or seeds.
json CountProgress(const std::string& unit, std::size_t done, std::size_t total) {
  return {{unit + "_done", done}, {unit + "_total", total}, {"fraction", Fraction(done, total)}};
}

json ErrorJson(const std::string& error) {
  return error.empty() ? json(nullptr) : json(error);
}

}  // namespace

std::string BlockLine(const detect::BlockResult& block, const std::vector<std::string>& group_names,
                      std::optional<detect::Detection>* detection) {
  if (!*detection && block.decision.kind == detect::DecisionKind::kFault) {
    *detection = detect::Detection{block.index, block.t_end_s, block.decision.group,
                                   block.decision.fault_class};
  }
  json line = api::BlockToJson(block, group_names, *detection);
  line["type"] = "block";
  return line.dump();
}

std::string DumpJson(const json& doc) {
  return doc.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string RecordsJson(const std::vector<experiment::CampaignRun>& runs) {
  json array = json::array();
  for (const auto& r : runs) array.push_back(api::CampaignRunToJson(r));
  return DumpJson(array);
}

json Job::TimesJson() const {
  return {{"created_at", FormatTime(created_at)},
          {"started_at", OptionalTime(started_at)},
          {"finished_at", OptionalTime(finished_at)}};
}

StoredJob Job::ToStored() const {
  StoredJob row;
  row.id = id;
  row.kind = kind;
  row.state = ToString(state);
  row.created_us = Micros(created_at);
  row.started_us = Micros(started_at);
  row.finished_us = Micros(finished_at);
  row.error = error;
  row.request = request_body;
  return row;
}

std::size_t Job::PlotBytes() const {
  std::size_t bytes = 0;
  for (const auto& [name, png] : plots) bytes += png.size();
  return bytes;
}

RunJob::RunJob(std::string id, experiment::RunRequest r, std::string body)
    : Job(std::move(id), "run", std::move(body)),
      request(std::move(r)),
      request_json(api::ToJson(request)),
      group_names(api::GroupNames(request.detector)),
      samples_total(request.scenario.SampleCount()) {}

std::size_t RunJob::MemoryBytes() const {
  std::size_t bytes = sizeof(RunJob) + PlotBytes() + request_body.size() + sealed_status.size();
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
          {"summary", summary_json},
          {"residual_detection", residual_detection_json},
          {"error", ErrorJson(error)},
          {"links",
           {{"self", self},
            {"blocks", self + "/blocks"},
            {"samples", self + "/samples"},
            {"trajectory", self + "/plots/trajectory.png"},
            {"statistics", self + "/plots/statistics.png"},
            {"timeseries", self + "/plots/timeseries.png"}}}};
}

json RunJob::StreamEndJson() const {
  return {
      {"type", "end"},
      {"state", ToString(state)},
      {"blocks", block_lines.size()},
      {"detection", IsFinal(state) ? detection_json : api::DetectionToJson(detection, group_names)},
      {"record", record_json},
      {"error", ErrorJson(error)}};
}

void RunJob::SealResults() {
  calibration.reset();
  detection_json = api::DetectionToJson(detection, group_names);
  if (result) {
    summary_json = api::RunSummaryToJson(*result, request.detector);
    record_json = api::RecordToJson(result->record);
  }
}

StoredJob RunJob::ToStored() const {
  StoredJob row = Job::ToStored();
  if (!IsFinal(state)) return row;
  row.results = json{{"summary", summary_json},
                     {"record", record_json},
                     {"detection", detection_json},
                     {"residual_detection", residual_detection_json},
                     {"samples_done", samples_done.load()},
                     {"samples_total", samples_total}}
                    .dump();
  for (const auto& line : block_lines) row.blocks += line + "\n";
  return row;
}

CampaignJob::CampaignJob(std::string id, api::CampaignSpec s, std::vector<experiment::PlannedRun> p,
                         std::string body)
    : Job(std::move(id), "campaign", std::move(body)),
      spec(std::move(s)),
      request_json(api::ToJson(spec)),
      plan(std::move(p)),
      runs_total(plan.size()) {}

void CampaignJob::SetCalibrationId(const std::string& id) {
  calibration_id = id;
  request_json["base"]["detector"]["calibration_id"] = id;
}

std::size_t CampaignJob::MemoryBytes() const {
  std::size_t bytes = sizeof(CampaignJob) + PlotBytes() + request_body.size() +
                      sealed_status.size() + records_json.size() + records_csv.size() +
                      residual_records_json.size() +
                      plan.capacity() * (sizeof(experiment::PlannedRun) + 512);
  if (result) bytes += result->runs.capacity() * (sizeof(experiment::CampaignRun) + 64);
  return bytes;
}

json CampaignJob::StatusJson() const {
  const std::string self = "/v1/campaigns/" + id;
  json links = {{"self", self}, {"records", self + "/records"}, {"summary", self + "/summary"}};
  if (std::holds_alternative<experiment::FaultTimeSweep>(spec.kind)) {
    links["plot"] = self + "/plots/sweep.png";
    if (spec.base.scenario.recovery.enabled) {
      links["recovery_depth_plot"] = self + "/plots/recovery_depth.png";
      links["recovery_heading_plot"] = self + "/plots/recovery_heading.png";
    }
  }
  if (std::holds_alternative<experiment::ParameterStudy>(spec.kind)) {
    links["plot"] = self + "/plots/study.png";
  }
  return {{"id", id},
          {"kind", api::CampaignKindName(spec.kind)},
          {"state", ToString(state)},
          {"times", TimesJson()},
          {"progress", CountProgress("runs", runs_done.load(), runs_total)},
          {"request", request_json},
          {"summary", summary_json},
          {"error", ErrorJson(error)},
          {"links", links}};
}

void CampaignJob::SealResults() {
  calibration.reset();
  if (result && state == JobState::kSucceeded) {
    summary_json = api::CampaignResultSummaryToJson(*result);
    if (!result->residual_methods.empty()) {
      residual_records_json = DumpJson(api::CampaignResidualRunsToJson(*result));
    }
  }
  if (result) {
    has_records = true;
    records_json = RecordsJson(result->runs);
    std::ostringstream csv;
    experiment::WriteCampaignRecordsCsv(csv, result->runs);
    records_csv = csv.str();
  }
}

StoredJob CampaignJob::ToStored() const {
  StoredJob row = Job::ToStored();
  if (!IsFinal(state)) return row;
  row.results =
      json{{"summary", summary_json},
           {"has_records", has_records},
           {"runs_done", runs_done.load()},
           {"runs_total", runs_total},
           {"residual_detection",
            residual_records_json.empty() ? json(nullptr) : json::parse(residual_records_json)}}
          .dump();
  row.records_json = records_json;
  row.records_csv = records_csv;
  return row;
}

CalibrationJob::CalibrationJob(std::string id, api::CalibrationRequest r, std::string body)
    : Job(std::move(id), "calibration", std::move(body)),
      request(std::move(r)),
      request_json(api::CalibrationRequestToJson(request.scenario, request.settings)),
      scenario_hash(api::ScenarioHash(request.scenario)),
      runs_total(request.settings.SimulatedRuns()) {}

std::size_t CalibrationJob::MemoryBytes() const {
  // The in-memory calibration holds about as many doubles as its model has numbers (~20 bytes
  // of text each).
  std::size_t bytes =
      sizeof(CalibrationJob) + request_body.size() + sealed_status.size() + model_json.size();
  if (calibration) bytes += model_json.size() / 2;
  return bytes;
}

json CalibrationJob::StatusJson() const {
  const std::string self = "/v1/calibrations/" + id;
  return {{"id", id},
          {"state", ToString(state)},
          {"times", TimesJson()},
          {"progress", CountProgress("runs", runs_done.load(), runs_total)},
          {"scenario_hash", scenario_hash},
          {"request", request_json},
          {"summary", summary_json},
          {"error", ErrorJson(error)},
          {"links", {{"self", self}, {"model", self + "/model"}}}};
}

void CalibrationJob::SealResults() {
  if (calibration && state == JobState::kSucceeded) {
    summary_json = api::CalibrationSummaryToJson(*calibration);
    model_json = DumpJson(api::CalibrationToModel(*calibration));
  }
}

StoredJob CalibrationJob::ToStored() const {
  StoredJob row = Job::ToStored();
  if (!IsFinal(state)) return row;
  row.results =
      json{{"summary", summary_json}, {"runs_done", runs_done.load()}, {"runs_total", runs_total}}
          .dump();
  row.records_json = model_json;
  return row;
}

EvaluationJob::EvaluationJob(std::string id, api::EvaluationRequest r, std::string body)
    : Job(std::move(id), "evaluation", std::move(body)),
      request(std::move(r)),
      request_json({{"calibration_id", request.calibration_id},
                    {"evaluation", api::EvaluationSettingsToJson(request.settings)}}),
      seeds_total(static_cast<std::size_t>(request.settings.seeds)) {}

std::size_t EvaluationJob::MemoryBytes() const {
  std::size_t bytes = sizeof(EvaluationJob) + request_body.size() + sealed_status.size() +
                      runs_json.size() + runs_csv.size();
  if (result) bytes += result->runs.capacity() * (sizeof(experiment::EvaluationRun) + 256);
  return bytes;
}

json EvaluationJob::StatusJson() const {
  const std::string self = "/v1/evaluations/" + id;
  return {{"id", id},
          {"state", ToString(state)},
          {"times", TimesJson()},
          {"progress", CountProgress("seeds", seeds_done.load(), seeds_total)},
          {"request", request_json},
          {"summary", summary_json},
          {"error", ErrorJson(error)},
          {"links",
           {{"self", self},
            {"runs", self + "/runs"},
            {"calibration", "/v1/calibrations/" + request.calibration_id}}}};
}

void EvaluationJob::SealResults() {
  calibration.reset();
  if (result && state == JobState::kSucceeded) {
    summary_json = {{"methods", api::MethodSummariesToJson(result->summaries)}};
    runs_json = DumpJson(api::EvaluationRunsToJson(*result));
    runs_csv = api::EvaluationRunsToCsv(*result);
  }
  result.reset();  // the sealed documents are all the routes serve
}

StoredJob EvaluationJob::ToStored() const {
  StoredJob row = Job::ToStored();
  if (!IsFinal(state)) return row;
  row.results = json{
      {"summary", summary_json},
      {"seeds_done", seeds_done.load()},
      {"seeds_total",
       seeds_total}}.dump();
  row.records_json = runs_json;
  row.records_csv = runs_csv;
  return row;
}

namespace {

// A job as the database holds it, back in memory. Throws (std::exception) when the stored
// request no longer parses.
std::shared_ptr<Job> RestoredJob(const StoredJob& row) {
  const json request = json::parse(row.request);
  const json results = row.results.empty() ? json::object() : json::parse(row.results);
  std::shared_ptr<Job> job;
  if (row.kind == "run") {
    json run_request = request;
    std::vector<api::FieldProblem> problems;
    const auto calibration_id = api::TakeCalibrationId(run_request, "", &problems);
    auto run = std::make_shared<RunJob>(row.id, api::ParseRunRequest(run_request), row.request);
    if (calibration_id) {
      run->calibration_id = *calibration_id;
      run->request_json["detector"]["calibration_id"] = *calibration_id;
    }
    run->residual_detection_json = results.value("residual_detection", json(nullptr));
    run->summary_json = results.value("summary", json(nullptr));
    run->record_json = results.value("record", json(nullptr));
    run->detection_json = results.value("detection", json(nullptr));
    run->samples_done = results.value("samples_done", std::size_t{0});
    std::istringstream lines(row.blocks);
    for (std::string line; std::getline(lines, line);) run->block_lines.push_back(line);
    job = run;
  } else if (row.kind == "campaign") {
    json campaign_request = request;
    std::vector<api::FieldProblem> problems;
    std::optional<std::string> calibration_id;
    if (campaign_request.contains("base")) {
      calibration_id = api::TakeCalibrationId(campaign_request["base"], "/base", &problems);
    }
    auto campaign = std::make_shared<CampaignJob>(
        row.id, api::ParseCampaignSpec(campaign_request, std::numeric_limits<std::size_t>::max()),
        std::vector<experiment::PlannedRun>{}, row.request);
    if (calibration_id) campaign->SetCalibrationId(*calibration_id);
    const json residual = results.value("residual_detection", json(nullptr));
    if (!residual.is_null()) campaign->residual_records_json = DumpJson(residual);
    campaign->summary_json = results.value("summary", json(nullptr));
    campaign->has_records = results.value("has_records", false);
    campaign->runs_done = results.value("runs_done", std::size_t{0});
    campaign->runs_total = results.value("runs_total", std::size_t{0});
    campaign->records_json = row.records_json;
    campaign->records_csv = row.records_csv;
    job = campaign;
  } else if (row.kind == "calibration") {
    auto calibration = std::make_shared<CalibrationJob>(
        row.id, api::ParseCalibrationRequest(request, std::numeric_limits<std::size_t>::max()),
        row.request);
    calibration->summary_json = results.value("summary", json(nullptr));
    calibration->runs_done = results.value("runs_done", std::size_t{0});
    calibration->model_json = row.records_json;
    job = calibration;
  } else if (row.kind == "evaluation") {
    auto evaluation = std::make_shared<EvaluationJob>(
        row.id, api::ParseEvaluationRequest(request, true, std::numeric_limits<std::size_t>::max()),
        row.request);
    evaluation->summary_json = results.value("summary", json(nullptr));
    evaluation->seeds_done = results.value("seeds_done", std::size_t{0});
    evaluation->runs_json = row.records_json;
    evaluation->runs_csv = row.records_csv;
    job = evaluation;
  } else {
    throw std::invalid_argument("unknown job kind '" + row.kind + "'");
  }
  job->restored = true;
  job->state = StateNamed(row.state);
  job->created_at = TimeOf(row.created_us);
  job->started_at = TimeOf(row.started_us);
  job->finished_at = TimeOf(row.finished_us);
  job->error = row.error;
  if (IsFinal(job->state)) job->sealed_status = DumpJson(job->StatusJson());
  return job;
}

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
  const int interrupted = database_->FailUnfinished("interrupted by restart", Micros(Clock::now()));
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
