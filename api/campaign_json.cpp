#include "api/campaign_json.h"

#include <cmath>

#include "api/calibration_json.h"
#include "api/field_reader.h"
#include "api/results_json.h"
#include "api/run_request_json.h"

namespace subfdc::api {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxStudyValues = 100;
const Bounds kFaultTimeS{0.0, sim::kMaxDurationS};
const Bounds kStepS{0.0, sim::kMaxDurationS, true};
const Bounds kAlpha{0.0, 1.0, true, true};

void ReadKind(FieldReader& r, sim::FaultKind* kind) {
  if (const auto k = r.Enum("fault_kind", FaultKindNames()))
    *kind = static_cast<sim::FaultKind>(*k);
}

template <typename T, typename ReadItem>
void ReadList(FieldReader& r, const char* key, std::vector<T>* out, ReadItem read) {
  const json* items = r.Array(key, 1, kMaxStudyValues);
  if (!items) return;
  out->clear();
  for (std::size_t i = 0; i < items->size(); ++i) {
    if (const auto v = read((*items)[i], AppendPointer(r.PointerTo(key), i))) {
      out->push_back(static_cast<T>(*v));
    }
  }
}

experiment::FaultTimeSweep ReadSweep(FieldReader r) {
  experiment::FaultTimeSweep s;
  ReadKind(r, &s.kind);
  r.Number("first_fault_s", 1.0, kFaultTimeS, &s.first_fault_s);
  r.Number("last_fault_s", 1.0, kFaultTimeS, &s.last_fault_s);
  r.Number("step_s", 1.0, kStepS, &s.step_s);
  if (s.last_fault_s < s.first_fault_s) {
    r.Problem(r.PointerTo("last_fault_s"), s.last_fault_s, "must not be before first_fault_s");
  }
  return s;
}

experiment::ParameterStudy ReadStudy(FieldReader r) {
  experiment::ParameterStudy s;
  auto* problems = r.problems();
  ReadKind(r, &s.kind);
  r.Number("fault_time_s", 1.0, kFaultTimeS, &s.fault_time_s);
  ReadList(r, "n_var", &s.n_var, [&](const json& v, const std::string& p) {
    return ReadInteger(v, p, 1, sim::kMeasuredVariableCount, problems);
  });
  ReadList(r, "n_obsv_minus_n_var", &s.n_obsv_minus_n_var,
           [&](const json& v, const std::string& p) {
             return ReadInteger(v, p, 1, kMaxNObsv - sim::kMeasuredVariableCount, problems);
           });
  ReadList(r, "alpha", &s.alpha,
           [&](const json& v, const std::string& p) { return ReadNumber(v, p, kAlpha, problems); });
  return s;
}

experiment::NoiseStudy ReadNoiseStudy(FieldReader r) {
  experiment::NoiseStudy s;
  r.Integer("seeds", 1, static_cast<long long>(experiment::kMaxCampaignRuns), &s.seeds);
  r.Unsigned("first_seed", kMaxSeed, &s.first_seed);
  r.Number("fault_time_s", 1.0, kFaultTimeS, &s.fault_time_s);
  std::vector<std::string_view> names = FaultKindNames();
  names.push_back("none");
  const json* cases = r.Array("cases", 1, names.size());
  if (cases) {
    s.cases.clear();
    for (std::size_t i = 0; i < cases->size(); ++i) {
      const auto k =
          ReadEnum((*cases)[i], AppendPointer(r.PointerTo("cases"), i), names, r.problems());
      if (!k) continue;
      if (static_cast<std::size_t>(*k) + 1 == names.size()) {
        s.cases.push_back(std::nullopt);
      } else {
        s.cases.push_back(static_cast<sim::FaultKind>(*k));
      }
    }
  }
  return s;
}

std::string KindPointer(const CampaignKind& kind) {
  return std::string("/") + CampaignKindName(kind);
}

json KindToJson(const CampaignKind& kind) {
  return std::visit(
      [](const auto& k) -> json {
        using T = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<T, experiment::FaultTimeSweep>) {
          return {{"fault_kind", sim::FaultKindName(k.kind)},
                  {"first_fault_s", k.first_fault_s},
                  {"last_fault_s", k.last_fault_s},
                  {"step_s", k.step_s}};
        } else if constexpr (std::is_same_v<T, experiment::ParameterStudy>) {
          return {{"fault_kind", sim::FaultKindName(k.kind)},
                  {"fault_time_s", k.fault_time_s},
                  {"n_var", k.n_var},
                  {"n_obsv_minus_n_var", k.n_obsv_minus_n_var},
                  {"alpha", k.alpha}};
        } else {
          json cases = json::array();
          for (const auto& c : k.cases) {
            cases.push_back(c ? std::string(sim::FaultKindName(*c)) : std::string("none"));
          }
          return {{"seeds", k.seeds},
                  {"first_seed", k.first_seed},
                  {"fault_time_s", k.fault_time_s},
                  {"cases", cases}};
        }
      },
      kind);
}

json OptionalNumber(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

}  // namespace

const char* CampaignKindName(const CampaignKind& kind) {
  return std::visit(
      [](const auto& k) {
        using T = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<T, experiment::FaultTimeSweep>) {
          return "sweep";
        } else if constexpr (std::is_same_v<T, experiment::ParameterStudy>) {
          return "parameter_study";
        } else {
          static_assert(std::is_same_v<T, experiment::NoiseStudy>,
                        "a campaign kind without a name");
          return "noise_study";
        }
      },
      kind);
}

std::vector<experiment::PlannedRun> PlanCampaign(const CampaignSpec& spec, std::size_t max_runs) {
  const std::string at = KindPointer(spec.kind);
  std::vector<experiment::PlannedRun> plan;
  try {
    plan = std::visit(
        [&](const auto& k) {
          using T = std::decay_t<decltype(k)>;
          if constexpr (std::is_same_v<T, experiment::FaultTimeSweep>) {
            // Count first: a huge sweep must be refused before it is built.
            const double count =
                std::floor((k.last_fault_s - k.first_fault_s) / k.step_s + 1e-9) + 1;
            if (count > static_cast<double>(max_runs)) {
              throw RequestError({{at + "/step_s", k.step_s,
                                   "the sweep has " + FormatNumber(count) + " runs; at most " +
                                       std::to_string(max_runs) + " are allowed"}});
            }
            return experiment::PlanSweep(spec.base, k);
          } else if constexpr (std::is_same_v<T, experiment::ParameterStudy>) {
            return experiment::PlanParameterStudy(spec.base, k);
          } else {
            if (!spec.base.scenario.DependsOnNoiseSeed()) {
              throw RequestError({{"/base/scenario/noise/variables", nullptr,
                                   "a noise study needs measurement noise, or a model mismatch "
                                   "without a seed of its own, in the base scenario"}});
            }
            return experiment::PlanNoiseStudy(spec.base, k);
          }
        },
        spec.kind);
  } catch (const std::invalid_argument& e) {
    throw RequestError({{at, nullptr, e.what()}});
  }
  if (plan.size() > max_runs) {
    throw RequestError({{at, nullptr,
                         "the campaign has " + std::to_string(plan.size()) + " runs; at most " +
                             std::to_string(max_runs) + " are allowed"}});
  }
  // Each planned request must pass the domain's rules (a study's n_obsv, a sweep's fault time
  // beyond the run, ...); report the first failing one at the kind's pointer.
  for (const auto& p : plan) {
    std::vector<FieldProblem> problems;
    if (!ValidateDomain(p.request, "", &problems)) {
      throw RequestError({{at, nullptr,
                           "run " + std::to_string(p.run.index) + " breaks a rule at " +
                               problems.front().pointer + ": " + problems.front().rule}});
    }
  }
  return plan;
}

CampaignSpec ParseCampaignSpec(const json& doc, std::size_t max_runs) {
  std::vector<FieldProblem> problems;
  CampaignSpec spec{experiment::PaperRunRequest(), experiment::FaultTimeSweep{}};
  {
    FieldReader root(&doc, "", &problems);
    if (const json* base = root.Get("base")) spec.base = ParseRunRequest(*base, "/base", &problems);
    int given = 0;
    for (const char* key : {"sweep", "parameter_study", "noise_study"}) given += root.Has(key);
    if (given != 1) {
      root.Problem("", nullptr, "give exactly one of sweep, parameter_study, noise_study");
    }
    if (root.Has("sweep")) spec.kind = ReadSweep(root.Object("sweep"));
    if (root.Has("parameter_study")) spec.kind = ReadStudy(root.Object("parameter_study"));
    if (root.Has("noise_study")) spec.kind = ReadNoiseStudy(root.Object("noise_study"));
    root.Get("sweep");
    root.Get("parameter_study");
    root.Get("noise_study");
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  PlanCampaign(spec, max_runs);
  return spec;
}

json ToJson(const CampaignSpec& spec) {
  return {{"base", ToJson(spec.base)}, {CampaignKindName(spec.kind), KindToJson(spec.kind)}};
}

json CampaignRunToJson(const experiment::CampaignRun& run) {
  json out = {
      {"index", run.index},
      {"fault_kind", run.fault_kind ? json(sim::FaultKindName(*run.fault_kind)) : json(nullptr)},
      {"fault_time_s", OptionalNumber(run.fault_time_s)},
      {"n_var", run.n_var == 0 ? json(nullptr) : json(run.n_var)},
      {"n_obsv", run.n_obsv},
      {"alpha", run.alpha},
      {"noise_seed", run.noise_seed ? json(*run.noise_seed) : json(nullptr)},
      {"record", run.error.empty() ? RecordToJson(run.record) : json(nullptr)},
      {"error", run.error.empty() ? json(nullptr) : json(run.error)}};
  if (run.recovery && run.error.empty()) out["recovery"] = RecoveryToJson(*run.recovery);
  return out;
}

json CampaignResidualRunsToJson(const experiment::CampaignResult& result) {
  json out = json::array();
  for (const auto& r : result.runs) {
    if (r.residual_verdicts.empty()) continue;
    out.push_back({{"index", r.index},
                   {"verdicts", VerdictsToJson(result.residual_methods, r.residual_verdicts)}});
  }
  return out;
}

json CampaignResultSummaryToJson(const experiment::CampaignResult& result) {
  json summary = CampaignSummaryToJson(result.summary);
  if (!result.residual_methods.empty()) {
    summary["residual_detection"] = MethodSummariesToJson(result.residual_summaries);
  }
  if (result.recovery) summary["recovery"] = RecoverySummaryToJson(*result.recovery);
  return summary;
}

json CampaignResultToJson(const experiment::CampaignResult& result) {
  json runs = json::array();
  for (const auto& r : result.runs) runs.push_back(CampaignRunToJson(r));
  json out = {{"planned_runs", result.planned_runs},
              {"finished_runs", result.runs.size()},
              {"cancelled", result.cancelled},
              {"summary", CampaignResultSummaryToJson(result)},
              {"runs", runs}};
  if (!result.residual_methods.empty())
    out["residual_detection"] = CampaignResidualRunsToJson(result);
  return out;
}

}  // namespace subfdc::api
