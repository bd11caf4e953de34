#pragma once
// The byte form every message between subfdc-mpi's processes uses: values in the machine's own
// byte order (every process of a job runs the same binary on the same architecture), doubles as
// their 8 bytes (bit for bit, NaN and signed zero included). An opt-X is a u8 flag (0 or 1) then
// X when 1; a str is a u32 length then its bytes; a matrix is rows u64, cols u64 then its
// doubles column by column; a vector is its size u64 then its doubles. The record and verdict
// layouts are those of cluster/campaign_run_codec.h.

#include <Eigen/Dense>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "experiment/robust_evaluation.h"

namespace subfdc::cluster {

class ByteWriter {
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
  void PutString(const std::string& s);
  void PutMatrix(const Eigen::MatrixXd& m);
  void PutVector(const Eigen::VectorXd& v);
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  /// `what` names the bytes in errors ("campaign runs at byte 12 of 40: ...").
  ByteReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  bool Flag();
  template <typename T>
  std::optional<T> GetOptional() {
    if (!Flag()) return std::nullopt;
    return Get<T>();
  }
  std::string GetString();
  Eigen::MatrixXd GetMatrix();
  Eigen::VectorXd GetVector();
  /// A count of items that take at least `item_bytes` each: fails when the rest cannot hold it.
  std::uint64_t GetCount(std::size_t item_bytes);
  bool AtEnd() const { return at_ == bytes_.size(); }
  std::size_t size() const { return bytes_.size(); }
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  void Need(std::size_t n) const;
  std::string_view bytes_;
  std::string what_;
  std::size_t at_ = 0;
};

void PutRecord(ByteWriter& w, const detect::RunRecord& r);
detect::RunRecord GetRecord(ByteReader& r);
void PutVerdict(ByteWriter& w, const experiment::MethodVerdict& v);
experiment::MethodVerdict GetVerdict(ByteReader& r);
/// A fault kind's byte back to the kind; fails for a byte no kind has.
sim::FaultKind GetFaultKind(const ByteReader& r, std::uint8_t kind);

}  // namespace subfdc::cluster
