#pragma once
// What runs produce, as JSON in wire units: blocks of the T² detector, the detection, run
// records and campaign summaries, and the samples (CSV and JSON with a unit in every column
// name). Every number written is finite; a value the domain leaves undefined is null.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "detect/block_detector.h"
#include "detect/campaign_statistics.h"
#include "experiment/csv_text.h"
#include "experiment/run_experiment.h"

namespace subfdc::api {

/// One block: {index, first_sample, last_sample, t_start_s, t_end_s, groups: [{name,
/// fault_class, status, n_var, threshold, t2_sum, exceeded}], decision: {kind, group,
/// fault_class}, detection}. `group_names`/`fault_classes` come from the detector settings, in
/// group order. `detection` is the first detection up to and including this block (the decision
/// so far), null before it.
nlohmann::json BlockToJson(const detect::BlockResult& block,
                           const std::vector<std::string>& group_names,
                           const std::optional<detect::Detection>& detection);

/// Group names of the settings, in order (for BlockToJson).
std::vector<std::string> GroupNames(const experiment::DetectorSettings& settings);
std::vector<std::string> GroupNames(const detect::DetectorConfig& config);

/// {block_index, t_s, group, fault_class} or null. `group_names` names the group.
nlohmann::json DetectionToJson(const std::optional<detect::Detection>& detection,
                               const std::vector<std::string>& group_names);

/// {fault_time_s, expected_class, detection_time_s, detected_class, run_end_s,
///  reported_detection_time_s, delay_s, outcome, correct}; absent values are null.
nlohmann::json RecordToJson(const detect::RunRecord& record);

/// A run's recovery section: {switch_t_s, controller, frozen_angle_deg, speed_kn_after, from_t_s,
/// peak_depth_excursion_ft, depth_excursion_before_switch_ft, peak_pitch_deg, peak_roll_deg,
/// peak_heading_error_deg, heading_error_before_switch_deg, final_depth_error_ft,
/// final_heading_error_deg, band_ft, return_within_band_s}; switch_t_s,
/// controller, frozen_angle_deg and return_within_band_s are null when absent.
nlohmann::json RecoveryToJson(const experiment::RecoveryOutcome& recovery);
/// A campaign's recovery figures: counts, and {count, median, p95, max} of each excursion (in the
/// unit its name carries).
nlohmann::json RecoverySummaryToJson(const experiment::RecoverySummary& summary);

/// A finished run: {record, detection, blocks (count), samples (count), cancelled}, and
/// {recovery} when the scenario asked for it.
nlohmann::json RunSummaryToJson(const experiment::RunResult& result,
                                const experiment::DetectorSettings& settings);

/// {total, counts{correct, ...}, rates{correct, ...}, delays{correct, misclassified, detected:
/// {count, mean_s, median_s, max_s}}}.
nlohmann::json CampaignSummaryToJson(const detect::CampaignSummary& summary);

/// {columns: [...], rows: [[...], ...]}: experiment::SampleColumns() and a SampleRow per sample,
/// non-finite numbers as null.
nlohmann::json SamplesToJson(const std::vector<sim::Sample>& samples);
/// experiment::WriteSamplesCsv's table, as the command-line tool writes it to a file.
std::string SamplesToCsv(const std::vector<sim::Sample>& samples);

/// The project's one CSV number and field format (experiment/csv_text.h).
using experiment::CsvField;
using experiment::FormatNumber;

}  // namespace subfdc::api
