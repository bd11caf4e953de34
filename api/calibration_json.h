#pragma once
// Calibration and evaluation documents in wire units (every name ends in its unit) <->
// experiment::CalibrationSettings, Calibration, EvaluationSettings and Evaluation. One set of
// serializers for the CLI (`subfdc calibrate`, `subfdc evaluate --calibration`) and the server
// (/v1/calibrations, /v1/evaluations, detector.calibration_id of a run request).
//
//   calibration request  {"scenario": <run request scenario>, "calibration": {settings}}
//   calibration summary  {scenario_hash, settings, methods: [{..., threshold, gumbel}], ...}
//   calibration model    the summary's content plus the whitening segments' matrices and every
//                        threshold run's maximum: what a stored calibration is reloaded from
//   evaluation request   {"calibration_id": "cal-1", "evaluation": {settings}}
//
// The model keeps the library's own numbers: whitening matrices and means in the channels' SI
// units (m, rad, m/s, rad/s; the model says so in "whitening_units"), noise-equivalent angles in
// radians (names end in _rad), doubles written with the shortest decimal that reads back to the
// same double (nlohmann's default), so ModelToCalibration(CalibrationToModel(c)) == c bit for bit.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/problem.h"
#include "experiment/residual_detection.h"
#include "experiment/robust_evaluation.h"

namespace subfdc::api {

/// Longest job id a request may name (calibration_id); ids the server makes are far shorter.
inline constexpr std::size_t kMaxJobIdLength = 64;

struct CalibrationRequest {
  sim::Scenario scenario;  ///< As parsed (faults, if any, are ignored by the calibration).
  experiment::CalibrationSettings settings;
};

/// Parses {"scenario", "calibration"}; the scenario with the run request's reader (pointers
/// /scenario/...), the settings field by field (pointers /calibration/...), then the domain's
/// rules. `max_runs` bounds model_runs + threshold_runs (a problem at /calibration/model_runs).
/// Throws RequestError listing every problem.
CalibrationRequest ParseCalibrationRequest(const nlohmann::json& doc, std::size_t max_runs);

/// The request document with every default spelled out; ParseCalibrationRequest reads it back to
/// the same scenario and settings bit for bit when they came from a parsed document.
nlohmann::json CalibrationRequestToJson(const sim::Scenario& scenario,
                                        const experiment::CalibrationSettings& settings);
nlohmann::json CalibrationSettingsToJson(const experiment::CalibrationSettings& settings);

/// The identity of a scenario apart from its faults and noise seed: "fnv1a64:<16 hex digits>",
/// the 64-bit FNV-1a hash of ScenarioToJson(scenario with no faults, noise_seed 0).dump().
/// FNV-1a, not a cryptographic hash: it tells a run's scenario from the one a calibration was
/// made for (an accidental difference), it does not guard against a forged one, and it needs no
/// library.
std::string ScenarioHash(const sim::Scenario& scenario);

/// {scenario_hash, runs, settings, methods: [{name, residual, whitening, chart, threshold,
/// gumbel: {location, scale}, maxima_count}], noise_equivalent_angle: {rudder_deg, ...}}.
nlohmann::json CalibrationSummaryToJson(const experiment::Calibration& calibration);

/// Everything a calibration holds: {format: "subfdc-calibration", version: 1, scenario_hash,
/// scenario, settings, whitening_units, whitening: [{residual, segment_samples, segments: [{mean,
/// static_whitener, intercept, transition, innovation_whitener}]}], methods: [{name, residual,
/// whitening, chart, threshold, gumbel, maxima}], noise_equivalent_angle_rad: {rudder_rad, ...}}.
/// Matrices are arrays of rows.
nlohmann::json CalibrationToModel(const experiment::Calibration& calibration);

/// A model document back to the calibration. Throws RequestError (pointers into the document)
/// when it is malformed: a missing or mistyped field, matrices of the wrong size, a scenario
/// hash that does not match its scenario, methods unlike its settings.
experiment::Calibration ModelToCalibration(const nlohmann::json& model);

struct EvaluationRequest {
  std::string calibration_id;  ///< Empty when the document has none (the CLI's file form).
  experiment::EvaluationSettings settings;
};

/// Parses {"calibration_id", "evaluation": {first_seed, seeds, fault_seeds, kinds, first_fault_s,
/// last_fault_s, undetectable_window_s}}; calibration_id is required when `need_id`. `max_runs`
/// bounds seeds + fault_seeds x kinds. Throws RequestError listing every problem.
EvaluationRequest ParseEvaluationRequest(const nlohmann::json& doc, bool need_id,
                                         std::size_t max_runs);
nlohmann::json EvaluationSettingsToJson(const experiment::EvaluationSettings& settings);

/// Per method: {name, no_fault_runs, false_alarms, false_alarm_upper_bound_per_run, detectable,
/// correct, correct_delay: {count, median_s, p95_s, max_s}, kinds: [{kind, runs, detectable,
/// unseen, correct, misclassified, missed, premature, undetectable_detected, correct_delay}]}
/// (an evaluation's summaries, or a calibrated campaign's).
nlohmann::json MethodSummariesToJson(const std::vector<experiment::MethodSummary>& summaries);

/// The runs, one row per run per method, as a JSON array of flat objects and as CSV with the
/// same columns (EvaluationRunColumns()).
nlohmann::json EvaluationRunsToJson(const experiment::Evaluation& evaluation);
std::string EvaluationRunsToCsv(const experiment::Evaluation& evaluation);
const std::vector<std::string>& EvaluationRunColumns();

/// Per method of a CalibrationJudge::JudgeRun: {method, alarm_time_s, detection_time_s,
/// detected_class, outcome, jam_time_s, jam_angle_deg, decided_by_margin, log_likelihood_margins:
/// {<class>: l_best - l}} (estimates null without a diagnosis); `names` are the calibration's
/// methods then "paper".
nlohmann::json VerdictsToJson(const std::vector<std::string>& names,
                              const std::vector<experiment::MethodVerdict>& verdicts);

/// The method names a calibration's verdicts come in: its methods, then "paper".
std::vector<std::string> VerdictMethodNames(const experiment::Calibration& calibration);

/// detector.calibration_id of a run request document `doc` (at JSON pointer `pointer` of the
/// request: "" for a run, "/base" for a campaign's base run): removed from `doc` (so the run
/// request's own reader, which does not know it, reads the rest) and returned; a value that is
/// not a string of 1 to 64 characters is a problem at <pointer>/detector/calibration_id.
std::optional<std::string> TakeCalibrationId(nlohmann::json& doc, const std::string& pointer,
                                             std::vector<FieldProblem>* problems);

}  // namespace subfdc::api
