#pragma once
// Reading a request document field by field. Every read checks type and range and records a
// FieldProblem (JSON pointer, value, rule) instead of throwing, so one response lists every
// problem. Absent fields keep the caller's default. Fields nobody read are reported as unknown
// when the reader is destroyed (the schemas say additionalProperties: false), so a typo such as
// "depth_m" for "depth_ft" is an error, not a silent default.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "api/problem.h"

namespace subfdc::api {

/// A closed or open interval [lo, hi], (lo, hi], ...
struct Bounds {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  bool Contains(double v) const;
  /// "must lie in (0, 90]".
  std::string Rule() const;
};

/// The offending value as it goes into a problem: scalars as they are (long strings cut),
/// arrays and objects as null (they can be large; the pointer says where they are).
nlohmann::json ProblemValue(const nlohmann::json& value);

class FieldReader {
 public:
  /// `node` null means the object is absent: reads keep defaults. A non-object node is reported
  /// ("must be an object") and then treated as absent.
  FieldReader(const nlohmann::json* node, std::string pointer, std::vector<FieldProblem>* problems);
  ~FieldReader();
  FieldReader(const FieldReader&) = delete;
  FieldReader& operator=(const FieldReader&) = delete;

  bool present() const { return node_ != nullptr; }
  const std::string& pointer() const { return pointer_; }
  std::string PointerTo(std::string_view key) const;
  std::vector<FieldProblem>* problems() const { return problems_; }

  /// The raw field (marked as known), or null when absent.
  const nlohmann::json* Get(std::string_view key);
  bool Has(std::string_view key) const;
  FieldReader Object(std::string_view key);

  /// A finite number in wire units within `bounds`; stored as wire * factor (SI). Returns
  /// whether the field was present and good.
  bool Number(std::string_view key, double factor, const Bounds& bounds, double* si);
  bool Integer(std::string_view key, long long lo, long long hi, int* out);
  bool Unsigned(std::string_view key, std::uint64_t hi, std::uint64_t* out);
  bool String(std::string_view key, std::size_t min_length, std::size_t max_length,
              std::string* out);
  /// A JSON boolean.
  bool Boolean(std::string_view key, bool* out);
  /// A string among `names`: its index.
  std::optional<int> Enum(std::string_view key, const std::vector<std::string_view>& names);
  /// An array of at most `max_items` (at least `min_items`), or null when absent or wrong.
  const nlohmann::json* Array(std::string_view key, std::size_t min_items, std::size_t max_items);

  void Problem(const std::string& pointer, const nlohmann::json& value, const std::string& rule);

 private:
  const nlohmann::json* node_;
  std::string pointer_;
  std::vector<FieldProblem>* problems_;
  std::set<std::string, std::less<>> known_;
};

/// Free-standing checks of one value at `pointer` (array items); they record problems. A number
/// written -0 is read as +0.
std::optional<double> ReadNumber(const nlohmann::json& value, const std::string& pointer,
                                 const Bounds& bounds, std::vector<FieldProblem>* problems);
std::optional<long long> ReadInteger(const nlohmann::json& value, const std::string& pointer,
                                     long long lo, long long hi,
                                     std::vector<FieldProblem>* problems);
std::optional<int> ReadEnum(const nlohmann::json& value, const std::string& pointer,
                            const std::vector<std::string_view>& names,
                            std::vector<FieldProblem>* problems);
std::optional<std::string> ReadString(const nlohmann::json& value, const std::string& pointer,
                                      std::size_t min_length, std::size_t max_length,
                                      std::vector<FieldProblem>* problems);

/// "one of a, b, c".
std::string OneOfRule(const std::vector<std::string_view>& names);

}  // namespace subfdc::api
