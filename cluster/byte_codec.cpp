#include "cluster/byte_codec.h"

#include <limits>
#include <stdexcept>

namespace subfdc::cluster {

void ByteWriter::PutString(const std::string& s) {
  if (s.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("a text to send is longer than 4 GiB");
  }
  Put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
  bytes_ += s;
}

void ByteWriter::PutMatrix(const Eigen::MatrixXd& m) {
  Put<std::uint64_t>(static_cast<std::uint64_t>(m.rows()));
  Put<std::uint64_t>(static_cast<std::uint64_t>(m.cols()));
  // An empty matrix's data() may be null, which memcpy must not be given even for 0 bytes.
  if (m.size() > 0) {
    bytes_.append(reinterpret_cast<const char*>(m.data()),
                  static_cast<std::size_t>(m.size()) * sizeof(double));
  }
}

void ByteWriter::PutVector(const Eigen::VectorXd& v) {
  Put<std::uint64_t>(static_cast<std::uint64_t>(v.size()));
  if (v.size() > 0) {
    bytes_.append(reinterpret_cast<const char*>(v.data()),
                  static_cast<std::size_t>(v.size()) * sizeof(double));
  }
}

bool ByteReader::Flag() {
  const auto flag = Get<std::uint8_t>();
  if (flag > 1) Fail("flag " + std::to_string(flag) + ", not 0 or 1");
  return flag == 1;
}

std::string ByteReader::GetString() {
  const auto size = Get<std::uint32_t>();
  Need(size);
  std::string s(bytes_.substr(at_, size));
  at_ += size;
  return s;
}

Eigen::MatrixXd ByteReader::GetMatrix() {
  const auto rows = Get<std::uint64_t>();
  const auto cols = Get<std::uint64_t>();
  const std::size_t left = (bytes_.size() - at_) / sizeof(double);
  if (rows > left || (rows > 0 && cols > left / rows)) {
    Fail("matrix of " + std::to_string(rows) + " x " + std::to_string(cols) + " exceeds the bytes");
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  const std::size_t n = static_cast<std::size_t>(m.size()) * sizeof(double);
  if (n > 0) std::memcpy(m.data(), bytes_.data() + at_, n);  // data() may be null when empty.
  at_ += n;
  return m;
}

Eigen::VectorXd ByteReader::GetVector() {
  const auto size = GetCount(sizeof(double));
  Eigen::VectorXd v(static_cast<Eigen::Index>(size));
  const std::size_t n = static_cast<std::size_t>(size) * sizeof(double);
  if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n);  // data() may be null when empty.
  at_ += n;
  return v;
}

std::uint64_t ByteReader::GetCount(std::size_t item_bytes) {
  const auto count = Get<std::uint64_t>();
  if (count > (bytes_.size() - at_) / item_bytes) {
    Fail("count " + std::to_string(count) + " exceeds the bytes");
  }
  return count;
}

void ByteReader::Fail(const std::string& what) const {
  throw std::invalid_argument(what_ + " at byte " + std::to_string(at_) + " of " +
                              std::to_string(bytes_.size()) + ": " + what);
}

void ByteReader::Need(std::size_t n) const {
  if (bytes_.size() - at_ < n) Fail("truncated (" + std::to_string(n) + " bytes needed)");
}

sim::FaultKind GetFaultKind(const ByteReader& r, std::uint8_t kind) {
  if (kind > static_cast<std::uint8_t>(sim::FaultKind::kBowPlaneJam)) {
    r.Fail("fault kind " + std::to_string(kind));
  }
  return static_cast<sim::FaultKind>(kind);
}

void PutRecord(ByteWriter& w, const detect::RunRecord& r) {
  w.PutOptional(r.fault_time_s);
  w.PutString(r.expected_class);
  w.PutOptional(r.detection_time_s);
  w.PutString(r.detected_class);
  w.Put<double>(r.run_end_s);
  w.Put<std::uint8_t>(static_cast<std::uint8_t>(r.outcome));
}

detect::RunRecord GetRecord(ByteReader& r) {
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

void PutVerdict(ByteWriter& w, const experiment::MethodVerdict& v) {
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

experiment::MethodVerdict GetVerdict(ByteReader& r) {
  experiment::MethodVerdict v;
  v.record = GetRecord(r);
  v.alarm_time_s = r.GetOptional<double>();
  if (!r.Flag()) return v;
  experiment::SignatureDiagnosis& d = v.diagnosis.emplace();
  d.kind = GetFaultKind(r, r.Get<std::uint8_t>());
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
    c.kind = GetFaultKind(r, r.Get<std::uint8_t>());
    c.log_likelihood = r.Get<double>();
    c.jam_time_s = r.Get<double>();
    c.jam_angle_rad = r.Get<double>();
    d.classes.push_back(c);
  }
  return v;
}

}  // namespace subfdc::cluster
