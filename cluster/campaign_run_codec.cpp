#include "cluster/campaign_run_codec.h"

#include <cstdint>
#include <stdexcept>

#include "cluster/byte_codec.h"

namespace subfdc::cluster {

namespace {

constexpr std::uint8_t kNoFaultKind = 255;

void PutRecovery(ByteWriter& w, const std::optional<experiment::RecoveryOutcome>& recovery) {
  w.Put<std::uint8_t>(recovery ? 1 : 0);
  if (!recovery) return;
  const experiment::RecoveryOutcome& o = *recovery;
  w.PutOptional(o.switch_t_s);
  w.PutString(o.controller);
  w.PutOptional(o.frozen_angle_rad);
  for (const double v :
       {o.speed_after_m_s, o.from_t_s, o.peak_depth_error_m, o.depth_error_before_switch_m,
        o.peak_pitch_rad, o.peak_roll_rad, o.peak_heading_error_rad,
        o.heading_error_before_switch_rad, o.final_heading_error_rad, o.final_depth_error_m}) {
    w.Put<double>(v);
  }
  w.PutOptional(o.return_within_band_s);
}

std::optional<experiment::RecoveryOutcome> GetRecovery(ByteReader& r) {
  if (!r.Flag()) return std::nullopt;
  experiment::RecoveryOutcome o;
  o.switch_t_s = r.GetOptional<double>();
  o.controller = r.GetString();
  o.frozen_angle_rad = r.GetOptional<double>();
  for (double* v :
       {&o.speed_after_m_s, &o.from_t_s, &o.peak_depth_error_m, &o.depth_error_before_switch_m,
        &o.peak_pitch_rad, &o.peak_roll_rad, &o.peak_heading_error_rad,
        &o.heading_error_before_switch_rad, &o.final_heading_error_rad, &o.final_depth_error_m}) {
    *v = r.Get<double>();
  }
  o.return_within_band_s = r.GetOptional<double>();
  return o;
}

}  // namespace

std::string EncodeCampaignRuns(const std::vector<experiment::CampaignRun>& runs) {
  ByteWriter w;
  w.Put<std::uint64_t>(runs.size());
  for (const auto& run : runs) {
    w.Put<std::uint64_t>(run.index);
    w.Put<std::uint8_t>(run.fault_kind ? static_cast<std::uint8_t>(*run.fault_kind) : kNoFaultKind);
    w.PutOptional(run.fault_time_s);
    w.Put<std::int32_t>(run.n_var);
    w.Put<std::int32_t>(run.n_obsv);
    w.Put<double>(run.alpha);
    w.PutOptional(run.noise_seed);
    PutRecord(w, run.record);
    w.Put<std::uint32_t>(static_cast<std::uint32_t>(run.deciding_margins.size()));
    for (const auto& m : run.deciding_margins) w.PutOptional(m);
    w.PutString(run.error);
    w.Put<std::uint32_t>(static_cast<std::uint32_t>(run.residual_verdicts.size()));
    for (const auto& v : run.residual_verdicts) PutVerdict(w, v);
    PutRecovery(w, run.recovery);
  }
  return w.Take();
}

std::vector<experiment::CampaignRun> DecodeCampaignRuns(std::string_view bytes) {
  ByteReader r(bytes, "campaign runs");
  const auto count = r.Get<std::uint64_t>();
  // A run takes at least 55 bytes: a count beyond the buffer is corrupt, not a huge campaign.
  if (count > bytes.size()) r.Fail("run count " + std::to_string(count) + " exceeds the bytes");
  std::vector<experiment::CampaignRun> runs(static_cast<std::size_t>(count));
  for (auto& run : runs) {
    run.index = static_cast<std::size_t>(r.Get<std::uint64_t>());
    const auto kind = r.Get<std::uint8_t>();
    if (kind != kNoFaultKind) run.fault_kind = GetFaultKind(r, kind);
    run.fault_time_s = r.GetOptional<double>();
    run.n_var = r.Get<std::int32_t>();
    run.n_obsv = r.Get<std::int32_t>();
    run.alpha = r.Get<double>();
    run.noise_seed = r.GetOptional<std::uint64_t>();
    run.record = GetRecord(r);
    const auto margins = r.Get<std::uint32_t>();
    if (margins > bytes.size()) r.Fail("margin count " + std::to_string(margins));
    run.deciding_margins.reserve(margins);
    for (std::uint32_t m = 0; m < margins; ++m) {
      run.deciding_margins.push_back(r.GetOptional<double>());
    }
    run.error = r.GetString();
    const auto verdicts = r.Get<std::uint32_t>();
    if (verdicts > bytes.size()) r.Fail("verdict count " + std::to_string(verdicts));
    run.residual_verdicts.reserve(verdicts);
    for (std::uint32_t v = 0; v < verdicts; ++v) run.residual_verdicts.push_back(GetVerdict(r));
    run.recovery = GetRecovery(r);
  }
  if (!r.AtEnd()) r.Fail("bytes after the last run");
  return runs;
}

}  // namespace subfdc::cluster
