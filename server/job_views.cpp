// The jobs' JSON views: their state names, the request each holds as JSON, the status
// documents, the block stream's lines and end, and the documents sealed on the final state.

#include <algorithm>
#include <sstream>

#include "api/results_json.h"
#include "api/run_request_json.h"
#include "experiment/campaign_table.h"
#include "server/jobs.h"
#include "server/log.h"

namespace subfdc::server {

using nlohmann::json;

namespace {

json OptionalTime(const std::optional<Clock::time_point>& t) {
  return t ? json(FormatTime(*t)) : json(nullptr);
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

RunJob::RunJob(std::string id, experiment::RunRequest r, std::string body)
    : Job(std::move(id), "run", std::move(body)),
      request(std::move(r)),
      request_json(api::ToJson(request)),
      group_names(api::GroupNames(request.detector)),
      samples_total(request.scenario.SampleCount()) {}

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
  judges.reset();
  detection_json = api::DetectionToJson(detection, group_names);
  if (result) {
    summary_json = api::RunSummaryToJson(*result, request.detector);
    record_json = api::RecordToJson(result->record);
  }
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

CalibrationJob::CalibrationJob(std::string id, api::CalibrationRequest r, std::string body)
    : Job(std::move(id), "calibration", std::move(body)),
      request(std::move(r)),
      request_json(api::CalibrationRequestToJson(request.scenario, request.settings)),
      scenario_hash(api::ScenarioHash(request.scenario)),
      runs_total(request.settings.PassRuns()) {}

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

EvaluationJob::EvaluationJob(std::string id, api::EvaluationRequest r, std::string body)
    : Job(std::move(id), "evaluation", std::move(body)),
      request(std::move(r)),
      request_json({{"calibration_id", request.calibration_id},
                    {"evaluation", api::EvaluationSettingsToJson(request.settings)}}),
      seeds_total(static_cast<std::size_t>(request.settings.seeds)) {}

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

}  // namespace subfdc::server
