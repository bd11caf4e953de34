#pragma once
// The run request document: {"scenario": {...}, "detector": {...}} in wire units (feet, knots,
// degrees, seconds; every name ends in its unit) <-> experiment::RunRequest (SI, radians).
// Every field is optional; an absent one keeps the paper's value (experiment::PaperRunRequest),
// so {} is the paper run and ToJson(PaperRunRequest()) spells every default out. Lists (faults,
// noise variables, groups) replace the default list as a whole.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/problem.h"
#include "experiment/run_experiment.h"

namespace subfdc::api {

/// Limits of the document beyond the domain's own (sim::Scenario, detect::DetectorConfig).
inline constexpr int kMaxNObsv = 10000;
inline constexpr int kMaxParallelAnalysisMatrices = 200;
inline constexpr std::size_t kMaxGroups = 8;
inline constexpr std::size_t kMaxNameLength = 100;
/// Largest seed: integers beyond 2^53 do not survive a JSON number in every client.
inline constexpr std::uint64_t kMaxSeed = 9007199254740991ULL;

/// Parses and validates a run request. Throws RequestError listing every problem: types, ranges
/// and unknown fields first; when those pass, the domain's rules (RunRequest::Validate), each
/// mapped to the pointer of the field it names.
experiment::RunRequest ParseRunRequest(const nlohmann::json& doc);

/// The same, appending problems (pointers prefixed by `pointer`) instead of throwing; the result
/// is meaningful only when no problem was added.
experiment::RunRequest ParseRunRequest(const nlohmann::json& doc, const std::string& pointer,
                                       std::vector<FieldProblem>* problems);

/// Runs RunRequest::Validate and, if it throws FieldError, appends one problem at the pointer
/// (under `pointer`) of the field it names (RunRequestRoutes). Returns whether it passed.
bool ValidateDomain(const experiment::RunRequest& request, const std::string& pointer,
                    std::vector<FieldProblem>* problems);

class FieldReader;
/// The detector's retained components: "n_var" (`n_var` when absent, 1 to `max_n_var`) or
/// "parallel_analysis" {matrices, seed}, not both. Shared by run requests and /v1/monitor.
detect::ComponentSelection ReadComponents(FieldReader& r, int n_var, long long max_n_var);

/// The full document of a request, every field spelled out. ParseRunRequest(ToJson(r)) == r for
/// every r that ToJson produced from a parsed document (wire values round to 12 digits).
nlohmann::json ToJson(const experiment::RunRequest& request);
nlohmann::json ScenarioToJson(const sim::Scenario& scenario);
nlohmann::json DetectorToJson(const experiment::DetectorSettings& detector);

/// Wire names of enumerations.
const std::vector<std::string_view>& FaultKindNames();        ///< stern_plane_jam, rudder_jam, ...
const std::vector<std::string_view>& MeasuredVariableKeys();  ///< depth, pitch, ...

}  // namespace subfdc::api
