#pragma once
// Command-line arguments of the subfdc commands: `--flag value`, `--flag=value` and bare
// `--switch`, typed values with messages that name the flag, and the usage error they throw.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace subfdc::cli {

/// A bad flag or flag value; commands print it and exit with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` as a T (int, unsigned, double), the whole text and finite. Throws UsageError naming
/// the flag and the text.
template <typename T>
T ParseNumber(const std::string& flag, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(flag + " " + text + ": not a valid number");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) throw UsageError(flag + " " + text + ": must be finite");
  }
  return value;
}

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

}  // namespace subfdc::cli
