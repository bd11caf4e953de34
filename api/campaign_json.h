#pragma once
// Campaign documents: {"base": <run request>, "sweep" | "parameter_study" | "noise_study": {...}}
// in wire units, the plan they make, and their results (per-run records as JSON and CSV).

#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "api/problem.h"
#include "experiment/campaign.h"

namespace subfdc::api {

using CampaignKind =
    std::variant<experiment::FaultTimeSweep, experiment::ParameterStudy, experiment::NoiseStudy>;

struct CampaignSpec {
  experiment::RunRequest base;  ///< The paper's run when "base" is absent.
  CampaignKind kind;
};

/// "sweep", "parameter_study" or "noise_study".
const char* CampaignKindName(const CampaignKind& kind);

/// Parses a campaign document and plans it. Exactly one of sweep, parameter_study, noise_study
/// must be given. `max_runs` bounds the plan (a larger one is a problem at the kind's pointer).
/// Throws RequestError listing every problem.
CampaignSpec ParseCampaignSpec(const nlohmann::json& doc, std::size_t max_runs);

/// The runs of a spec (experiment::PlanSweep etc.); throws RequestError for a plan the domain
/// rejects or one over max_runs.
std::vector<experiment::PlannedRun> PlanCampaign(const CampaignSpec& spec, std::size_t max_runs);

/// The document of a spec with every default spelled out; ParseCampaignSpec reads it back.
nlohmann::json ToJson(const CampaignSpec& spec);

/// One run: {index, fault_kind, fault_time_s, n_var, n_obsv, alpha, noise_seed, record, error},
/// and {recovery} (RecoveryToJson) when the run's scenario asked for it.
nlohmann::json CampaignRunToJson(const experiment::CampaignRun& run);
/// The calibrated methods' verdicts per run, for a campaign run with a calibration:
/// [{index, verdicts: VerdictsToJson}] over the runs that have them (empty without one).
nlohmann::json CampaignResidualRunsToJson(const experiment::CampaignResult& result);
/// The summary: CampaignSummaryToJson(result.summary), with a calibration also
/// "residual_detection": MethodSummariesToJson(result.residual_summaries), with recovery also
/// "recovery": RecoverySummaryToJson(*result.recovery).
nlohmann::json CampaignResultSummaryToJson(const experiment::CampaignResult& result);
/// {planned_runs, finished_runs, cancelled, summary: CampaignResultSummaryToJson, runs: [...]},
/// with a calibration also residual_detection: CampaignResidualRunsToJson.
nlohmann::json CampaignResultToJson(const experiment::CampaignResult& result);

}  // namespace subfdc::api
