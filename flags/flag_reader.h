#pragma once
// Command-line flags of subfdc and subfdc-server: `--flag value`, `--flag=value` and bare
// `--switch`, typed values with messages that name the flag, the value and the rule, and the
// usage error they throw.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

namespace subfdc::flags {

/// A bad flag or flag value. An invalid_argument, as the libraries' rule violations are: a tool
/// reports both as bad input (subfdc and subfdc-server exit with status 2).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws UsageError "FLAG = 'VALUE': RULE".
[[noreturn]] void Reject(const std::string& flag, const std::string& value,
                         const std::string& rule);

/// `value` as the help text and the messages print it: integers in decimal, doubles in the
/// shortest form that reads back to the same double, bools as on/off, text as it is.
template <typename T>
std::string FormatValue(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "on" : "off";
  } else if constexpr (std::is_arithmetic_v<T>) {
    char text[64];
    const auto [end, ec] = std::to_chars(text, text + sizeof text, value);
    return ec == std::errc() ? std::string(text, end) : std::string("?");
  } else {
    return std::string(value);
  }
}

/// `text` as a T (an integer type or double), the whole text and finite. Throws UsageError
/// naming the flag and the text.
template <typename T>
T ParseNumber(const std::string& flag, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    Reject(flag, text, std::is_integral_v<T> ? "not a valid integer" : "not a valid number");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) Reject(flag, text, "must be finite");
  }
  return value;
}

/// ParseNumber, then `lo` <= value <= `hi`; the message names the interval.
template <typename T>
T ParseInRange(const std::string& flag, const std::string& text, T lo, T hi) {
  const T value = ParseNumber<T>(flag, text);
  if (value < lo || value > hi) {
    Reject(flag, text, "must lie in [" + FormatValue(lo) + ", " + FormatValue(hi) + "]");
  }
  return value;
}

/// "on" -> true, "off" -> false; anything else throws UsageError.
bool ParseOnOff(const std::string& flag, const std::string& text);

/// `s` split at every `sep` (empty parts kept).
std::vector<std::string> SplitOn(const std::string& s, char sep);

/// Walks the arguments flag by flag.
class FlagReader {
 public:
  explicit FlagReader(std::vector<std::string> args) : args_(std::move(args)) {}

  /// Moves to the next flag; false when none is left.
  bool Next();
  const std::string& flag() const { return flag_; }
  /// The flag's value: the text after '=' or the next argument. Throws UsageError if absent.
  std::string Value();
  /// For a switch: throws UsageError if a value was attached with '='.
  void NoValue() const;
  /// Throws UsageError "unknown argument".
  [[noreturn]] void Unknown() const;

 private:
  std::vector<std::string> args_;
  std::size_t next_ = 0;
  std::string flag_;
  std::string inline_value_;
  bool has_inline_value_ = false;
};

}  // namespace subfdc::flags
