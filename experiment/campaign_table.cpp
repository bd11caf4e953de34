#include "experiment/campaign_table.h"

#include <cstdio>

namespace subfdc::experiment {

namespace {

void WriteNumber(std::ostream& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out << buffer;
}

void WriteDelays(std::ostream& out, const char* what, const detect::DelayStatistics& d) {
  char line[160];
  std::snprintf(line, sizeof line,
                "  %-14s %6d runs, delay mean %7.3f s, median %7.3f s, max %7.3f s\n", what,
                d.count, d.mean_s, d.median_s, d.max_s);
  out << line;
}

}  // namespace

void WriteCampaignRecordsCsv(std::ostream& out, const CampaignResult& campaign) {
  out << "index,fault_kind,fault_time_s,n_var,n_obsv,alpha,noise_seed,detection_time_s,"
         "reported_detection_time_s,delay_s,detected_class,outcome,error\n";
  for (const auto& run : campaign.runs) {
    const auto& r = run.record;
    out << run.index << ',' << (run.fault_kind ? sim::FaultKindName(*run.fault_kind) : "none")
        << ',';
    if (run.fault_time_s) WriteNumber(out, *run.fault_time_s);
    out << ',' << run.n_var << ',' << run.n_obsv << ',';
    WriteNumber(out, run.alpha);
    out << ',';
    if (run.noise_seed) out << *run.noise_seed;
    out << ',';
    if (r.detection_time_s) WriteNumber(out, *r.detection_time_s);
    out << ',';
    if (run.error.empty()) WriteNumber(out, r.ReportedDetectionTimeS());
    out << ',';
    if (run.fault_time_s && r.detection_time_s)
      WriteNumber(out, *r.detection_time_s - *run.fault_time_s);
    out << ',' << r.detected_class << ','
        << (run.error.empty() ? detect::ToString(r.outcome) : "error") << ',';
    // Errors are free text: keep the CSV one line per run.
    for (const char c : run.error) out << (c == ',' || c == '\n' ? ';' : c);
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

}  // namespace subfdc::experiment
