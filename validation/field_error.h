#pragma once
// The error every Validate of the libraries throws: the rule broken, in words, and the field that
// broke it as data (a path of member names and array indices), so that a caller maps the field to
// its own name for it (api/field_routes.h maps it to a JSON pointer) without reading the message.
// Header-only; depends on the standard library alone, so that sim/ and detect/ may both use it.

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace subfdc {

/// A field inside a validated value: member names and array indices from the value down, e.g.
/// {"faults", 3, "time_s"} in a Scenario. Empty: the value as a whole.
class FieldPath {
 public:
  using Step = std::variant<std::string, std::size_t>;

  FieldPath() = default;
  FieldPath(std::initializer_list<Step> steps) : steps_(steps) {}

  const std::vector<Step>& steps() const { return steps_; }
  bool empty() const { return steps_.empty(); }

  /// This path with `inner` appended: the field `inner` of the value this path names.
  FieldPath operator/(const FieldPath& inner) const {
    FieldPath out = *this;
    out.steps_.insert(out.steps_.end(), inner.steps_.begin(), inner.steps_.end());
    return out;
  }

  /// "faults[3].time_s". `any_index` replaces every index ("faults[#].time_s") when given.
  std::string Text(const char* any_index = nullptr) const {
    std::string out;
    for (const Step& step : steps_) {
      if (const auto* member = std::get_if<std::string>(&step)) {
        if (!out.empty()) out += '.';
        out += *member;
      } else {
        out += '[';
        out += any_index != nullptr ? any_index : std::to_string(std::get<std::size_t>(step));
        out += ']';
      }
    }
    return out;
  }

  bool operator==(const FieldPath&) const = default;

 private:
  std::vector<Step> steps_;
};

/// A value broke a rule. what() is the whole message (it names the field in the words of the
/// library that threw); path() names the field as data, relative to the value being validated.
/// A std::invalid_argument, so that callers not interested in the field need not know this type.
class FieldError : public std::invalid_argument {
 public:
  FieldError(FieldPath path, const std::string& message)
      : std::invalid_argument(message), path_(std::move(path)) {}

  const FieldPath& path() const noexcept { return path_; }

  /// The same error seen from the value that holds this one at `outer`.
  FieldError Within(const FieldPath& outer) const { return FieldError(outer / path_, what()); }

 private:
  FieldPath path_;
};

/// Runs `validate` (a Validate of a member at `outer`), rethrowing its FieldError relative to the
/// holder.
template <typename Validate>
void ValidateWithin(const FieldPath& outer, const Validate& validate) {
  try {
    validate();
  } catch (const FieldError& e) {
    throw e.Within(outer);
  }
}

}  // namespace subfdc
