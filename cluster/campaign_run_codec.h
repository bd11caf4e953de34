#pragma once
// A campaign's runs as bytes, for the processes of a job to send their runs to the one that
// writes the outputs. Every field of experiment::CampaignRun that the records CSV, the summary,
// the figures and the calibrated methods' outputs use travels, doubles as their 8 bytes (bit
// for bit, NaN and signed zero included), so the gathered runs equal the computed ones exactly.
//
// Format, per run, in the machine's own byte order (every process of a job runs the same
// binary on the same architecture): index u64; fault_kind u8 (255: none); fault_time_s
// opt-f64; n_var i32; n_obsv i32; alpha f64; noise_seed opt-u64; record: fault_time_s opt-f64,
// expected_class str, detection_time_s opt-f64, detected_class str, run_end_s f64, outcome u8;
// deciding_margins u32 count then opt-f64 each; error str; residual_verdicts u32 count, each:
// record (as above), alarm_time_s opt-f64, diagnosis flag u8 and, when 1, kind u8,
// decision_time_s f64, by_margin u8, jam_time_s f64, jam_angle_rad f64, log_likelihood f64,
// no_fault_log_likelihood f64, classes u32 count then (kind u8, log_likelihood f64, jam_time_s
// f64, jam_angle_rad f64) each; recovery flag u8 and, when 1, switch_t_s opt-f64, controller
// str, frozen_angle_rad opt-f64, then f64 each: speed_after_m_s, from_t_s, peak_depth_error_m,
// depth_error_before_switch_m, peak_pitch_rad, peak_roll_rad, peak_heading_error_rad,
// heading_error_before_switch_rad, final_heading_error_rad, final_depth_error_m; then
// return_within_band_s opt-f64. An opt-X is a u8 flag (0 or 1) then X when 1; a str is a u32
// length then its bytes. The buffer starts with the u64 run count.

#include <string>
#include <string_view>
#include <vector>

#include "experiment/campaign.h"

namespace subfdc::cluster {

/// The runs as bytes (see the format above), the calibrated verdicts included.
std::string EncodeCampaignRuns(const std::vector<experiment::CampaignRun>& runs);

/// The runs EncodeCampaignRuns wrote. Throws std::invalid_argument naming the byte offset when
/// the bytes are truncated, too long, or hold a value no run has (an unknown fault kind or
/// outcome, a flag other than 0 or 1).
std::vector<experiment::CampaignRun> DecodeCampaignRuns(std::string_view bytes);

}  // namespace subfdc::cluster
