// Jobs as rows of the database (server/job_database.h) and back.

#include "server/job_rows.h"

#include <limits>
#include <sstream>
#include <stdexcept>

#include "api/run_request_json.h"

namespace subfdc::server {

using nlohmann::json;

namespace {

std::optional<std::int64_t> OptionalMicros(const std::optional<Clock::time_point>& t) {
  return t ? std::optional<std::int64_t>(EpochMicros(*t)) : std::nullopt;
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

}  // namespace

std::int64_t EpochMicros(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count();
}

StoredJob Job::ToStored() const {
  StoredJob row;
  row.id = id;
  row.kind = kind;
  row.state = ToString(state);
  row.created_us = EpochMicros(created_at);
  row.started_us = OptionalMicros(started_at);
  row.finished_us = OptionalMicros(finished_at);
  row.error = error;
  row.request = request_body;
  return row;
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

StoredJob CalibrationJob::ToStored() const {
  StoredJob row = Job::ToStored();
  if (!IsFinal(state)) return row;
  row.results =
      json{{"summary", summary_json}, {"runs_done", runs_done.load()}, {"runs_total", runs_total}}
          .dump();
  row.records_json = model_json;
  return row;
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

}  // namespace subfdc::server
