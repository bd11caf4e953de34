#pragma once
// A campaign's per-run records and its summary as text: CSV (one row per run, units in the column
// names) and a plain-text summary for terminals and reports. The command-line tool and the server
// write records with this one writer.

#include <ostream>
#include <vector>

#include "experiment/campaign.h"

namespace subfdc::experiment {

/// Columns: index, fault_kind (empty without a fault), fault_time_s, n_var (empty with parallel
/// analysis), n_obsv, alpha, noise_seed, detection_time_s (empty when nothing was detected),
/// detected_class, reported_detection_time_s (the paper's convention: end of run when missed),
/// delay_s (detection minus fault time, negative when premature), outcome ("error" for a failed
/// run), error. When some run has a recovery section, then also: switch_t_s, controller,
/// frozen_angle_deg, speed_kn_after, peak_depth_excursion_ft, depth_excursion_before_switch_ft,
/// peak_pitch_deg, peak_roll_deg, peak_heading_error_deg, heading_error_before_switch_deg,
/// final_depth_error_ft, final_heading_error_deg, return_within_band_s (empty where the run
/// has none). Numbers in shortest round-trip form, text fields quoted as RFC 4180 says.
void WriteCampaignRecordsCsv(std::ostream& out, const std::vector<CampaignRun>& runs);

/// Counts and rates of every outcome, mean/median/max delay for correct and misclassified runs.
void WriteCampaignSummary(std::ostream& out, const detect::CampaignSummary& summary);

/// The recovery figures of a campaign: switches, runs back within the band, and median / p95 /
/// max of the peak depth excursion and heading error, with their shares before the switch.
void WriteRecoverySummary(std::ostream& out, const RecoverySummary& summary);

}  // namespace subfdc::experiment
