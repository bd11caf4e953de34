#include "experiment/campaign_table.h"

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "experiment/csv_text.h"

namespace subfdc::experiment {

namespace {

constexpr double kFeetPerMeter = 1.0 / sim::kFeetToMeters;
constexpr double kDegreesPerRadian = 1.0 / sim::kDegToRad;
// The recovery columns of the records, in order; a run without a recovery section leaves each
// of them empty.
constexpr const char* kRecoveryHeader =
    ",switch_t_s,controller,frozen_angle_deg,speed_kn_after,peak_depth_excursion_ft,"
    "depth_excursion_before_switch_ft,peak_pitch_deg,peak_roll_deg,peak_heading_error_deg,"
    "heading_error_before_switch_deg,final_depth_error_ft,final_heading_error_deg,"
    "return_within_band_s";
constexpr std::size_t CountCommas(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text) n += c == ',';
  return n;
}
constexpr std::size_t kRecoveryColumns = CountCommas(kRecoveryHeader);
static_assert(kRecoveryColumns == 13);

std::string Number(const std::optional<double>& value, double scale = 1.0) {
  return value ? FormatNumber(*value * scale) : std::string();
}

void WriteDelays(std::ostream& out, const char* what, const detect::DelayStatistics& d) {
  char line[160];
  std::snprintf(line, sizeof line,
                "  %-14s %6d runs, delay mean %7.3f s, median %7.3f s, max %7.3f s\n", what,
                d.count, d.mean_s, d.median_s, d.max_s);
  out << line;
}

void WriteSpread(std::ostream& out, const char* what, const Spread& s, double scale,
                 const char* unit) {
  char line[160];
  std::snprintf(line, sizeof line, "  %-34s median %8.2f %s, p95 %8.2f %s, max %8.2f %s\n", what,
                s.median * scale, unit, s.p95 * scale, unit, s.max * scale, unit);
  out << line;
}

void WriteRecoveryColumns(std::ostream& out, const std::optional<RecoveryOutcome>& recovery) {
  if (!recovery) {
    out << std::string(kRecoveryColumns, ',');
    return;
  }
  const RecoveryOutcome& r = *recovery;
  out << ',' << Number(r.switch_t_s) << ',' << CsvField(r.controller) << ','
      << Number(r.frozen_angle_rad, kDegreesPerRadian) << ','
      << FormatNumber(r.speed_after_m_s / sim::kKnotsToMetersPerSecond) << ','
      << FormatNumber(r.peak_depth_error_m * kFeetPerMeter) << ','
      << FormatNumber(r.depth_error_before_switch_m * kFeetPerMeter) << ','
      << FormatNumber(r.peak_pitch_rad * kDegreesPerRadian) << ','
      << FormatNumber(r.peak_roll_rad * kDegreesPerRadian) << ','
      << FormatNumber(r.peak_heading_error_rad * kDegreesPerRadian) << ','
      << FormatNumber(r.heading_error_before_switch_rad * kDegreesPerRadian) << ','
      << FormatNumber(r.final_depth_error_m * kFeetPerMeter) << ','
      << FormatNumber(r.final_heading_error_rad * kDegreesPerRadian) << ','
      << Number(r.return_within_band_s);
}

}  // namespace

void WriteCampaignRecordsCsv(std::ostream& out, const std::vector<CampaignRun>& runs) {
  const bool recovery =
      std::any_of(runs.begin(), runs.end(), [](const CampaignRun& r) { return r.recovery; });
  out << "index,fault_kind,fault_time_s,n_var,n_obsv,alpha,noise_seed,detection_time_s,"
         "detected_class,reported_detection_time_s,delay_s,outcome,error";
  if (recovery) {
    out << kRecoveryHeader;
  }
  out << '\n';
  for (const auto& run : runs) {
    const bool ok = run.error.empty();
    const auto& r = run.record;
    std::optional<double> delay;
    if (ok && run.fault_time_s && r.detection_time_s)
      delay = *r.detection_time_s - *run.fault_time_s;
    out << run.index << ',' << (run.fault_kind ? sim::FaultKindName(*run.fault_kind) : "") << ','
        << Number(run.fault_time_s) << ',' << (run.n_var ? std::to_string(run.n_var) : "") << ','
        << run.n_obsv << ',' << FormatNumber(run.alpha) << ','
        << (run.noise_seed ? std::to_string(*run.noise_seed) : "") << ','
        << (ok ? Number(r.detection_time_s) : "") << ',' << (ok ? CsvField(r.detected_class) : "")
        << ',' << (ok ? FormatNumber(r.ReportedDetectionTimeS()) : "") << ',' << Number(delay)
        << ',' << (ok ? detect::ToString(r.outcome) : "error") << ',' << CsvField(run.error);
    if (recovery) WriteRecoveryColumns(out, ok ? run.recovery : std::nullopt);
    out << '\n';
  }
}

void WriteCampaignSummary(std::ostream& out, const detect::CampaignSummary& s) {
  char line[160];
  std::snprintf(line, sizeof line, "runs %d\n", s.total);
  out << line;
  const std::pair<const char*, std::pair<int, double>> rows[] = {
      {"correct", {s.correct, s.correct_rate}},
      {"misclassified", {s.misclassified, s.misclassified_rate}},
      {"missed", {s.missed, s.missed_rate}},
      {"premature", {s.premature, s.premature_rate}},
      {"false alarm", {s.false_alarm, s.false_alarm_rate}},
      {"true negative", {s.true_negative, s.true_negative_rate}},
  };
  for (const auto& [name, value] : rows) {
    std::snprintf(line, sizeof line, "  %-14s %6d (%5.1f %%)\n", name, value.first,
                  100.0 * value.second);
    out << line;
  }
  WriteDelays(out, "correct", s.correct_delay);
  WriteDelays(out, "misclassified", s.misclassified_delay);
}

void WriteRecoverySummary(std::ostream& out, const RecoverySummary& s) {
  char line[200];
  std::snprintf(line, sizeof line,
                "recovery: %d runs, %d switched (%d to the injected jam's controller), %d back "
                "within %.0f ft of the depth reference at the end\n",
                s.runs, s.switched, s.matching_controller, s.back_within_band,
                kRecoveryBandM * kFeetPerMeter);
  out << line;
  WriteSpread(out, "peak depth excursion", s.peak_depth_error_m, kFeetPerMeter, "ft");
  WriteSpread(out, "  up to the switch", s.depth_error_before_switch_m, kFeetPerMeter, "ft");
  WriteSpread(out, "peak heading error", s.peak_heading_error_rad, kDegreesPerRadian, "deg");
  WriteSpread(out, "  up to the switch", s.heading_error_before_switch_rad, kDegreesPerRadian,
              "deg");
  if (s.return_within_band_s.count > 0) {
    WriteSpread(out, "back within the band after", s.return_within_band_s, 1.0, "s");
  }
}

}  // namespace subfdc::experiment
