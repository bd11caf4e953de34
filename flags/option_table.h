#pragma once
// A table of a tool's options over one settings struct: each option's name, value, rule and
// help written once, applied by the flag walker, and a help text that prints every default from
// the default settings themselves (so help and initializer cannot disagree).

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "flags/flag_reader.h"

namespace subfdc::flags {

template <typename Settings>
class OptionTable {
 public:
  /// Applies `value` of the option written as `flag` (for messages) to the settings.
  using Setter = std::function<void(Settings&, const std::string& flag, const std::string& value)>;
  /// The default as the help prints it, read from the default settings.
  using Shown = std::function<std::string(const Settings&)>;

  struct Option {
    std::string name;        ///< Without the leading "--".
    std::string value_name;  ///< Empty for a switch (no value).
    std::string help;        ///< What it sets, with the accepted range.
    Setter set;
    Shown shown_default;  ///< nullptr: the help shows no default.
  };

  /// An integer in [lo, hi], stored as the field's type.
  template <typename T>
  OptionTable& Integer(std::string name, T Settings::*field, long long lo, long long hi,
                       std::string help) {
    return Add({std::move(name), "N", Ranged(help, lo, hi),
                [field, lo, hi](Settings& s, const std::string& flag, const std::string& v) {
                  s.*field = static_cast<T>(ParseInRange<long long>(flag, v, lo, hi));
                },
                Default(field)});
  }

  /// A finite number in [lo, hi].
  OptionTable& Number(std::string name, double Settings::*field, double lo, double hi,
                      std::string help) {
    return Add({std::move(name), "X", Ranged(help, lo, hi),
                [field, lo, hi](Settings& s, const std::string& flag, const std::string& v) {
                  s.*field = ParseInRange<double>(flag, v, lo, hi);
                },
                Default(field)});
  }

  /// on or off.
  OptionTable& OnOff(std::string name, bool Settings::*field, std::string help) {
    return Add({std::move(name), "on|off", std::move(help),
                [field](Settings& s, const std::string& flag, const std::string& v) {
                  s.*field = ParseOnOff(flag, v);
                },
                Default(field)});
  }

  /// Non-empty text. The help shows the default unless it is empty (then `help` says what an
  /// unset value means).
  OptionTable& Text(std::string name, std::string Settings::*field, std::string value_name,
                    std::string help) {
    return Add({std::move(name), std::move(value_name), std::move(help),
                [field](Settings& s, const std::string& flag, const std::string& v) {
                  if (v.empty()) Reject(flag, v, "must not be empty");
                  s.*field = v;
                },
                [field](const Settings& s) { return s.*field; }});
  }

  /// A bare switch that turns `field` on.
  OptionTable& Switch(std::string name, bool Settings::*field, std::string help) {
    return Add({std::move(name), "", std::move(help),
                [field](Settings& s, const std::string&, const std::string&) { s.*field = true; },
                nullptr});
  }

  /// An option with its own rule; `value_name` empty makes it a switch (set gets "").
  OptionTable& Custom(std::string name, std::string value_name, std::string help, Setter set) {
    return Add({std::move(name), std::move(value_name), std::move(help), std::move(set), nullptr});
  }

  /// If the reader's flag is "--<name>" of an option here, applies it (reading its value or,
  /// for a switch, refusing one) and returns true.
  bool Apply(FlagReader& reader, Settings& settings) const {
    const std::string& flag = reader.flag();
    for (const Option& option : options_) {
      if (flag != "--" + option.name) continue;
      if (option.value_name.empty()) {
        reader.NoValue();
        option.set(settings, flag, "");
      } else {
        option.set(settings, flag, reader.Value());
      }
      return true;
    }
    return false;
  }

  const std::vector<Option>& options() const { return options_; }

  /// One line per option, "  --name VALUE  help (default D)", D printed from `defaults`.
  std::string Help(const Settings& defaults) const {
    std::size_t width = 0;
    for (const Option& option : options_) width = std::max(width, Head(option).size());
    std::string text;
    for (const Option& option : options_) {
      std::string head = Head(option);
      head.resize(width + 2, ' ');
      text += head + option.help;
      if (option.shown_default) {
        const std::string shown = option.shown_default(defaults);
        if (!shown.empty()) text += " (default " + shown + ")";
      }
      text += "\n";
    }
    return text;
  }

 private:
  template <typename T>
  static Shown Default(T Settings::*field) {
    return [field](const Settings& s) { return FormatValue(s.*field); };
  }

  template <typename T>
  static std::string Ranged(const std::string& help, T lo, T hi) {
    return help + ", in [" + FormatValue(lo) + ", " + FormatValue(hi) + "]";
  }

  static std::string Head(const Option& option) {
    return "  --" + option.name + (option.value_name.empty() ? "" : " " + option.value_name);
  }

  OptionTable& Add(Option option) {
    options_.push_back(std::move(option));
    return *this;
  }

  std::vector<Option> options_;
};

}  // namespace subfdc::flags
