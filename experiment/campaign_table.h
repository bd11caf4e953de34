#pragma once
// A campaign's per-run records and its summary as text: CSV (one row per run, units in the column
// names) and a plain-text summary for terminals and reports.

#include <ostream>

#include "experiment/campaign.h"

namespace subfdc::experiment {

/// Columns: index, fault_kind, fault_time_s, n_var, n_obsv, alpha, noise_seed,
/// detection_time_s (empty when nothing was detected), reported_detection_time_s (the paper's
/// convention: end of run when missed), delay_s, detected_class, outcome, error.
void WriteCampaignRecordsCsv(std::ostream& out, const CampaignResult& campaign);

/// Counts and rates of every outcome, mean/median/max delay for correct and misclassified runs.
void WriteCampaignSummary(std::ostream& out, const detect::CampaignSummary& summary);

}  // namespace subfdc::experiment
