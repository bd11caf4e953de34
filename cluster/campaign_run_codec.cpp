#include "cluster/campaign_run_codec.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

namespace subfdc::cluster {

namespace {

constexpr std::uint8_t kNoFaultKind = 255;

class Writer {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes_.append(raw, sizeof(T));
  }
  template <typename T>
  void PutOptional(const std::optional<T>& value) {
    Put<std::uint8_t>(value ? 1 : 0);
    if (value) Put<T>(*value);
  }
  void PutString(const std::string& s) {
    if (s.size() > std::numeric_limits<std::uint32_t>::max()) {
      throw std::invalid_argument("a campaign run's text is longer than 4 GiB");
    }
    Put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    bytes_ += s;
  }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  bool Flag() {
    const auto flag = Get<std::uint8_t>();
    if (flag > 1) Fail("flag " + std::to_string(flag) + ", not 0 or 1");
    return flag == 1;
  }
  template <typename T>
  std::optional<T> GetOptional() {
    if (!Flag()) return std::nullopt;
    return Get<T>();
  }
  std::string GetString() {
    const auto size = Get<std::uint32_t>();
    Need(size);
    std::string s(bytes_.substr(at_, size));
    at_ += size;
    return s;
  }
  std::size_t offset() const { return at_; }
  bool AtEnd() const { return at_ == bytes_.size(); }
  std::size_t size() const { return bytes_.size(); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument("campaign runs at byte " + std::to_string(at_) + " of " +
                                std::to_string(bytes_.size()) + ": " + what);
  }

 private:
  void Need(std::size_t n) const {
    if (bytes_.size() - at_ < n) Fail("truncated (" + std::to_string(n) + " bytes needed)");
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

void PutRecord(Writer& w, const detect::RunRecord& r) {
  w.PutOptional(r.fault_time_s);
  w.PutString(r.expected_class);
  w.PutOptional(r.detection_time_s);
  w.PutString(r.detected_class);
  w.Put<double>(r.run_end_s);
  w.Put<std::uint8_t>(static_cast<std::uint8_t>(r.outcome));
}

sim::FaultKind ToFaultKind(const Reader& r, std::uint8_t kind) {
  if (kind > static_cast<std::uint8_t>(sim::FaultKind::kBowPlaneJam)) {
    r.Fail("fault kind " + std::to_string(kind));
  }
  return static_cast<sim::FaultKind>(kind);
}

detect::RunRecord GetRecord(Reader& r) {
  detect::RunRecord record;
  record.fault_time_s = r.GetOptional<double>();
  record.expected_class = r.GetString();
  record.detection_time_s = r.GetOptional<double>();
  record.detected_class = r.GetString();
  record.run_end_s = r.Get<double>();
  const auto outcome = r.Get<std::uint8_t>();
  if (outcome > static_cast<std::uint8_t>(detect::RunOutcome::kTrueNegative)) {
    r.Fail("outcome " + std::to_string(outcome));
  }
  record.outcome = static_cast<detect::RunOutcome>(outcome);
  return record;
}

void PutVerdict(Writer& w, const experiment::MethodVerdict& v) {
  PutRecord(w, v.record);
  w.PutOptional(v.alarm_time_s);
  w.Put<std::uint8_t>(v.diagnosis ? 1 : 0);
  if (!v.diagnosis) return;
  const experiment::SignatureDiagnosis& d = *v.diagnosis;
  w.Put<std::uint8_t>(static_cast<std::uint8_t>(d.kind));
  w.Put<double>(d.decision_time_s);
  w.Put<std::uint8_t>(d.by_margin ? 1 : 0);
  w.Put<double>(d.jam_time_s);
  w.Put<double>(d.jam_angle_rad);
  w.Put<double>(d.log_likelihood);
  w.Put<double>(d.no_fault_log_likelihood);
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(d.classes.size()));
  for (const auto& c : d.classes) {
    w.Put<std::uint8_t>(static_cast<std::uint8_t>(c.kind));
    w.Put<double>(c.log_likelihood);
    w.Put<double>(c.jam_time_s);
    w.Put<double>(c.jam_angle_rad);
  }
}

experiment::MethodVerdict GetVerdict(Reader& r) {
  experiment::MethodVerdict v;
  v.record = GetRecord(r);
  v.alarm_time_s = r.GetOptional<double>();
  if (!r.Flag()) return v;
  experiment::SignatureDiagnosis& d = v.diagnosis.emplace();
  d.kind = ToFaultKind(r, r.Get<std::uint8_t>());
  d.decision_time_s = r.Get<double>();
  d.by_margin = r.Flag();
  d.jam_time_s = r.Get<double>();
  d.jam_angle_rad = r.Get<double>();
  d.log_likelihood = r.Get<double>();
  d.no_fault_log_likelihood = r.Get<double>();
  const auto classes = r.Get<std::uint32_t>();
  if (classes > r.size()) r.Fail("class count " + std::to_string(classes));
  for (std::uint32_t i = 0; i < classes; ++i) {
    experiment::ClassLikelihood c;
    c.kind = ToFaultKind(r, r.Get<std::uint8_t>());
    c.log_likelihood = r.Get<double>();
    c.jam_time_s = r.Get<double>();
    c.jam_angle_rad = r.Get<double>();
    d.classes.push_back(c);
  }
  return v;
}

void PutRecovery(Writer& w, const std::optional<experiment::RecoveryOutcome>& recovery) {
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

std::optional<experiment::RecoveryOutcome> GetRecovery(Reader& r) {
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
  Writer w;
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
  Reader r(bytes);
  const auto count = r.Get<std::uint64_t>();
  // A run takes at least 55 bytes: a count beyond the buffer is corrupt, not a huge campaign.
  if (count > bytes.size()) r.Fail("run count " + std::to_string(count) + " exceeds the bytes");
  std::vector<experiment::CampaignRun> runs(static_cast<std::size_t>(count));
  for (auto& run : runs) {
    run.index = static_cast<std::size_t>(r.Get<std::uint64_t>());
    const auto kind = r.Get<std::uint8_t>();
    if (kind != kNoFaultKind) run.fault_kind = ToFaultKind(r, kind);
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
