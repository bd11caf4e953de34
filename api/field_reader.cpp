#include "api/field_reader.h"

#include <cmath>
#include <cstdio>

namespace subfdc::api {

namespace {

constexpr std::size_t kMaxEchoedStringLength = 120;

std::string Format(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

}  // namespace

bool Bounds::Contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Bounds::Rule() const {
  return std::string("must be a finite number in ") + (lo_open ? "(" : "[") + Format(lo) + ", " +
         Format(hi) + (hi_open ? ")" : "]");
}

nlohmann::json ProblemValue(const nlohmann::json& value) {
  if (value.is_array() || value.is_object()) return nullptr;
  if (value.is_string() && value.get_ref<const std::string&>().size() > kMaxEchoedStringLength) {
    // Cut before a character, never inside one: the parsed string is valid UTF-8, and a cut
    // that splits a multi-byte character would make every later dump() of the problem throw.
    const std::string& text = value.get_ref<const std::string&>();
    std::size_t cut = kMaxEchoedStringLength;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    return text.substr(0, cut) + "...";
  }
  if (value.is_number_float() && !std::isfinite(value.get<double>())) return nullptr;
  return value;
}

std::string OneOfRule(const std::vector<std::string_view>& names) {
  std::string rule = "must be one of ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) rule += ", ";
    rule += names[i];
  }
  return rule;
}

std::optional<double> ReadNumber(const nlohmann::json& value, const std::string& pointer,
                                 const Bounds& bounds, std::vector<FieldProblem>* problems) {
  if (!value.is_number()) {
    problems->push_back({pointer, ProblemValue(value), bounds.Rule()});
    return std::nullopt;
  }
  const double v = value.get<double>();
  if (!std::isfinite(v) || !bounds.Contains(v)) {
    problems->push_back({pointer, ProblemValue(value), bounds.Rule()});
    return std::nullopt;
  }
  // -0 and 0 are one quantity. Reading both as +0 makes requests that compare equal the same bits,
  // which the recorded basis runs shared between such requests rely on (sim/basis_record.h).
  return v == 0.0 ? 0.0 : v;
}

std::optional<long long> ReadInteger(const nlohmann::json& value, const std::string& pointer,
                                     long long lo, long long hi,
                                     std::vector<FieldProblem>* problems) {
  const std::string rule =
      "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  long long v = 0;
  if (value.is_number_integer()) {
    if (value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
      problems->push_back({pointer, ProblemValue(value), rule});
      return std::nullopt;
    }
    v = value.get<long long>();
  } else if (value.is_number_float()) {
    const double d = value.get<double>();
    // JSON Schema's "integer" accepts 3.0; anything else is not an integer.
    if (!std::isfinite(d) || d != std::floor(d) || d < static_cast<double>(lo) ||
        d > static_cast<double>(hi)) {
      problems->push_back({pointer, ProblemValue(value), rule});
      return std::nullopt;
    }
    v = static_cast<long long>(d);
  } else {
    problems->push_back({pointer, ProblemValue(value), rule});
    return std::nullopt;
  }
  if (v < lo || v > hi) {
    problems->push_back({pointer, ProblemValue(value), rule});
    return std::nullopt;
  }
  return v;
}

std::optional<int> ReadEnum(const nlohmann::json& value, const std::string& pointer,
                            const std::vector<std::string_view>& names,
                            std::vector<FieldProblem>* problems) {
  if (value.is_string()) {
    const auto& s = value.get_ref<const std::string&>();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == s) return static_cast<int>(i);
    }
  }
  problems->push_back({pointer, ProblemValue(value), OneOfRule(names)});
  return std::nullopt;
}

std::optional<std::string> ReadString(const nlohmann::json& value, const std::string& pointer,
                                      std::size_t min_length, std::size_t max_length,
                                      std::vector<FieldProblem>* problems) {
  if (!value.is_string() || value.get_ref<const std::string&>().size() < min_length ||
      value.get_ref<const std::string&>().size() > max_length) {
    problems->push_back({pointer, ProblemValue(value),
                         "must be a string of " + std::to_string(min_length) + " to " +
                             std::to_string(max_length) + " characters"});
    return std::nullopt;
  }
  return value.get<std::string>();
}

FieldReader::FieldReader(const nlohmann::json* node, std::string pointer,
                         std::vector<FieldProblem>* problems)
    : node_(node), pointer_(std::move(pointer)), problems_(problems) {
  if (node_ && !node_->is_object()) {
    Problem(pointer_, ProblemValue(*node_), "must be an object");
    node_ = nullptr;
  }
}

FieldReader::~FieldReader() {
  if (!node_) return;
  for (const auto& [key, value] : node_->items()) {
    if (known_.find(key) == known_.end()) {
      problems_->push_back({AppendPointer(pointer_, key), ProblemValue(value), "unknown field"});
    }
  }
}

std::string FieldReader::PointerTo(std::string_view key) const {
  return AppendPointer(pointer_, std::string(key));
}

bool FieldReader::Has(std::string_view key) const {
  return node_ && node_->contains(key);
}

const nlohmann::json* FieldReader::Get(std::string_view key) {
  known_.emplace(key);
  if (!node_) return nullptr;
  const auto it = node_->find(key);
  return it == node_->end() ? nullptr : &*it;
}

FieldReader FieldReader::Object(std::string_view key) {
  return FieldReader(Get(key), PointerTo(key), problems_);
}

bool FieldReader::Number(std::string_view key, double factor, const Bounds& bounds, double* si) {
  const auto* v = Get(key);
  if (!v) return false;
  const auto value = ReadNumber(*v, PointerTo(key), bounds, problems_);
  if (!value) return false;
  *si = *value * factor;
  return true;
}

bool FieldReader::Integer(std::string_view key, long long lo, long long hi, int* out) {
  const auto* v = Get(key);
  if (!v) return false;
  const auto value = ReadInteger(*v, PointerTo(key), lo, hi, problems_);
  if (!value) return false;
  *out = static_cast<int>(*value);
  return true;
}

bool FieldReader::Unsigned(std::string_view key, std::uint64_t hi, std::uint64_t* out) {
  const auto* v = Get(key);
  if (!v) return false;
  const auto value = ReadInteger(*v, PointerTo(key), 0, static_cast<long long>(hi), problems_);
  if (!value) return false;
  *out = static_cast<std::uint64_t>(*value);
  return true;
}

bool FieldReader::Boolean(std::string_view key, bool* out) {
  const auto* v = Get(key);
  if (!v) return false;
  if (!v->is_boolean()) {
    Problem(PointerTo(key), ProblemValue(*v), "must be true or false");
    return false;
  }
  *out = v->get<bool>();
  return true;
}

bool FieldReader::String(std::string_view key, std::size_t min_length, std::size_t max_length,
                         std::string* out) {
  const auto* v = Get(key);
  if (!v) return false;
  auto value = ReadString(*v, PointerTo(key), min_length, max_length, problems_);
  if (!value) return false;
  *out = std::move(*value);
  return true;
}

std::optional<int> FieldReader::Enum(std::string_view key,
                                     const std::vector<std::string_view>& names) {
  const auto* v = Get(key);
  if (!v) return std::nullopt;
  return ReadEnum(*v, PointerTo(key), names, problems_);
}

const nlohmann::json* FieldReader::Array(std::string_view key, std::size_t min_items,
                                         std::size_t max_items) {
  const auto* v = Get(key);
  if (!v) return nullptr;
  if (!v->is_array() || v->size() < min_items || v->size() > max_items) {
    Problem(PointerTo(key), ProblemValue(*v),
            "must be an array of " + std::to_string(min_items) + " to " +
                std::to_string(max_items) + " items");
    return nullptr;
  }
  return v;
}

void FieldReader::Problem(const std::string& pointer, const nlohmann::json& value,
                          const std::string& rule) {
  problems_->push_back({pointer, value, rule});
}

}  // namespace subfdc::api
