#include "flags/flag_reader.h"

namespace subfdc::flags {

void Reject(const std::string& flag, const std::string& value, const std::string& rule) {
  throw UsageError(flag + " = '" + value + "': " + rule);
}

bool ParseOnOff(const std::string& flag, const std::string& text) {
  if (text != "on" && text != "off") Reject(flag, text, "must be on or off");
  return text == "on";
}

std::vector<std::string> SplitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto at = s.find(sep, start);
    parts.push_back(s.substr(start, at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

bool FlagReader::Next() {
  if (next_ >= args_.size()) return false;
  flag_ = args_[next_++];
  has_inline_value_ = false;
  if (const auto eq = flag_.find('='); flag_.rfind("--", 0) == 0 && eq != std::string::npos) {
    inline_value_ = flag_.substr(eq + 1);
    flag_ = flag_.substr(0, eq);
    has_inline_value_ = true;
  }
  return true;
}

std::string FlagReader::Value() {
  if (has_inline_value_) return inline_value_;
  if (next_ >= args_.size()) throw UsageError(flag_ + ": missing value");
  return args_[next_++];
}

void FlagReader::NoValue() const {
  if (has_inline_value_) throw UsageError(flag_ + " takes no value");
}

void FlagReader::Unknown() const {
  throw UsageError("unknown argument " + flag_);
}

}  // namespace subfdc::flags
