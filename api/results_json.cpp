#include "api/results_json.h"

#include <cmath>
#include <sstream>

#include "api/units.h"
#include "experiment/sample_table.h"

namespace subfdc::api {

namespace {

using nlohmann::json;

json Finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json Optional(const std::optional<double>& v) {
  return v ? Finite(*v) : json(nullptr);
}

json StringOrNull(const std::string& s) {
  return s.empty() ? json(nullptr) : json(s);
}

json DelayToJson(const detect::DelayStatistics& d) {
  return {{"count", d.count},
          {"mean_s", Finite(d.mean_s)},
          {"median_s", Finite(d.median_s)},
          {"max_s", Finite(d.max_s)}};
}

}  // namespace

std::vector<std::string> GroupNames(const experiment::DetectorSettings& settings) {
  std::vector<std::string> names;
  for (const auto& g : settings.groups) names.push_back(g.name);
  return names;
}

std::vector<std::string> GroupNames(const detect::DetectorConfig& config) {
  std::vector<std::string> names;
  for (const auto& g : config.groups) names.push_back(g.name);
  return names;
}

json DetectionToJson(const std::optional<detect::Detection>& detection,
                     const std::vector<std::string>& group_names) {
  if (!detection) return nullptr;
  const bool named =
      detection->group >= 0 && static_cast<std::size_t>(detection->group) < group_names.size();
  return {{"block_index", detection->block_index},
          {"t_s", Finite(detection->t_s)},
          {"group", named ? json(group_names[detection->group]) : json(nullptr)},
          {"fault_class", detection->fault_class}};
}

json BlockToJson(const detect::BlockResult& block, const std::vector<std::string>& group_names,
                 const std::optional<detect::Detection>& detection) {
  json groups = json::array();
  for (std::size_t i = 0; i < block.groups.size(); ++i) {
    const auto& g = block.groups[i];
    groups.push_back({{"name", i < group_names.size() ? group_names[i] : std::to_string(i)},
                      {"status", detect::ToString(g.status)},
                      {"n_var", g.n_var},
                      {"threshold", Optional(g.threshold)},
                      {"t2_sum", Optional(g.t2_sum)},
                      {"exceeded", g.exceeded}});
  }
  const auto& d = block.decision;
  const bool named = d.group >= 0 && static_cast<std::size_t>(d.group) < group_names.size();
  return {{"index", block.index},
          {"first_sample", block.first_sample},
          {"last_sample", block.last_sample},
          {"t_start_s", Finite(block.t_start_s)},
          {"t_end_s", Finite(block.t_end_s)},
          {"groups", groups},
          {"decision",
           {{"kind", detect::ToString(d.kind)},
            {"group", named ? json(group_names[d.group]) : json(nullptr)},
            {"fault_class", StringOrNull(d.fault_class)}}},
          {"detection", DetectionToJson(detection, group_names)}};
}

json RecordToJson(const detect::RunRecord& r) {
  json delay = nullptr;
  if (r.fault_time_s && r.detection_time_s && *r.detection_time_s >= *r.fault_time_s) {
    delay = Finite(*r.detection_time_s - *r.fault_time_s);
  }
  return {{"fault_time_s", Optional(r.fault_time_s)},
          {"expected_class", StringOrNull(r.expected_class)},
          {"detection_time_s", Optional(r.detection_time_s)},
          {"detected_class", StringOrNull(r.detected_class)},
          {"run_end_s", Finite(r.run_end_s)},
          {"reported_detection_time_s", Finite(r.ReportedDetectionTimeS())},
          {"delay_s", delay},
          {"outcome", detect::ToString(r.outcome)},
          {"correct", r.outcome == detect::RunOutcome::kCorrect ||
                          r.outcome == detect::RunOutcome::kTrueNegative}};
}

json RecoveryToJson(const experiment::RecoveryOutcome& r) {
  return {
      {"switch_t_s", Optional(r.switch_t_s)},
      {"controller", StringOrNull(r.controller)},
      {"frozen_angle_deg", r.frozen_angle_rad ? Finite(*r.frozen_angle_rad / kDeg) : json(nullptr)},
      {"speed_kn_after", Finite(r.speed_after_m_s / kKn)},
      {"from_t_s", Finite(r.from_t_s)},
      {"peak_depth_excursion_ft", Finite(r.peak_depth_error_m / kFt)},
      {"depth_excursion_before_switch_ft", Finite(r.depth_error_before_switch_m / kFt)},
      {"peak_pitch_deg", Finite(r.peak_pitch_rad / kDeg)},
      {"peak_roll_deg", Finite(r.peak_roll_rad / kDeg)},
      {"peak_heading_error_deg", Finite(r.peak_heading_error_rad / kDeg)},
      {"heading_error_before_switch_deg", Finite(r.heading_error_before_switch_rad / kDeg)},
      {"final_depth_error_ft", Finite(r.final_depth_error_m / kFt)},
      {"final_heading_error_deg", Finite(r.final_heading_error_rad / kDeg)},
      {"band_ft", Finite(experiment::kRecoveryBandM / kFt)},
      {"return_within_band_s", Optional(r.return_within_band_s)}};
}

namespace {

json SpreadToJson(const experiment::Spread& s, double unit) {
  return {{"count", s.count},
          {"median", Finite(s.median / unit)},
          {"p95", Finite(s.p95 / unit)},
          {"max", Finite(s.max / unit)}};
}

}  // namespace

json RecoverySummaryToJson(const experiment::RecoverySummary& s) {
  return {
      {"runs", s.runs},
      {"switched", s.switched},
      {"matching_controller", s.matching_controller},
      {"back_within_band", s.back_within_band},
      {"band_ft", Finite(experiment::kRecoveryBandM / kFt)},
      {"peak_depth_excursion_ft", SpreadToJson(s.peak_depth_error_m, kFt)},
      {"depth_excursion_before_switch_ft", SpreadToJson(s.depth_error_before_switch_m, kFt)},
      {"peak_heading_error_deg", SpreadToJson(s.peak_heading_error_rad, kDeg)},
      {"heading_error_before_switch_deg", SpreadToJson(s.heading_error_before_switch_rad, kDeg)},
      {"return_within_band_s", SpreadToJson(s.return_within_band_s, 1.0)}};
}

json RunSummaryToJson(const experiment::RunResult& result,
                      const experiment::DetectorSettings& settings) {
  json j = {{"record", RecordToJson(result.record)},
            {"detection", DetectionToJson(result.detection, GroupNames(settings))},
            {"blocks", result.blocks.size()},
            {"samples", result.samples_simulated},
            {"cancelled", result.cancelled}};
  if (result.recovery) j["recovery"] = RecoveryToJson(*result.recovery);
  return j;
}

json CampaignSummaryToJson(const detect::CampaignSummary& s) {
  return {{"total", s.total},
          {"counts",
           {{"correct", s.correct},
            {"misclassified", s.misclassified},
            {"missed", s.missed},
            {"premature", s.premature},
            {"false_alarm", s.false_alarm},
            {"true_negative", s.true_negative}}},
          {"rates",
           {{"correct", Finite(s.correct_rate)},
            {"misclassified", Finite(s.misclassified_rate)},
            {"missed", Finite(s.missed_rate)},
            {"premature", Finite(s.premature_rate)},
            {"false_alarm", Finite(s.false_alarm_rate)},
            {"true_negative", Finite(s.true_negative_rate)}}},
          {"delays",
           {{"correct", DelayToJson(s.correct_delay)},
            {"misclassified", DelayToJson(s.misclassified_delay)},
            {"detected", DelayToJson(s.detected_delay)}}}};
}

json SamplesToJson(const std::vector<sim::Sample>& samples) {
  json rows = json::array();
  for (const auto& s : samples) {
    json row = json::array();
    for (const double v : experiment::SampleRow(s)) row.push_back(Finite(v));
    rows.push_back(std::move(row));
  }
  return {{"columns", experiment::SampleColumns()}, {"rows", std::move(rows)}};
}

std::string SamplesToCsv(const std::vector<sim::Sample>& samples) {
  std::ostringstream out;
  experiment::WriteSamplesCsv(out, samples);
  return out.str();
}

}  // namespace subfdc::api
