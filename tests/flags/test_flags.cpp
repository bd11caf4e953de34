// The option toolkit: the flag walker, typed values with messages naming flag, value and rule,
// and an option table whose help prints each default from the defaults it is given.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "flags/option_table.h"

namespace subfdc::flags {
namespace {

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(FlagReader, ReadsSeparateAndAttachedValuesAndSwitches) {
  FlagReader r({"--a", "1", "--b=x=y", "--quiet", "stray"});
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.flag(), "--a");
  EXPECT_EQ(r.Value(), "1");
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.flag(), "--b");
  EXPECT_EQ(r.Value(), "x=y");  // only the first '=' separates
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(r.flag(), "--quiet");
  EXPECT_NO_THROW(r.NoValue());
  ASSERT_TRUE(r.Next());
  EXPECT_EQ(Message([&] { r.Unknown(); }), "unknown argument stray");
  EXPECT_FALSE(r.Next());
}

TEST(FlagReader, MissingAndUnwantedValuesAreNamed) {
  FlagReader last({"--n"});
  ASSERT_TRUE(last.Next());
  EXPECT_EQ(Message([&] { last.Value(); }), "--n: missing value");
  FlagReader attached({"--quiet=yes"});
  ASSERT_TRUE(attached.Next());
  EXPECT_EQ(Message([&] { attached.NoValue(); }), "--quiet takes no value");
}

TEST(TypedValues, WholeTextFiniteAndInRange) {
  EXPECT_EQ(ParseNumber<int>("--n", "-12"), -12);
  EXPECT_EQ(ParseNumber<std::uint64_t>("--seed", "18446744073709551615"), UINT64_MAX);
  EXPECT_DOUBLE_EQ(ParseNumber<double>("--x", "2.5e-3"), 0.0025);
  EXPECT_EQ(Message([] { ParseNumber<int>("--n", "12x"); }), "--n = '12x': not a valid integer");
  EXPECT_EQ(Message([] { ParseNumber<int>("--n", ""); }), "--n = '': not a valid integer");
  EXPECT_EQ(Message([] { ParseNumber<std::uint64_t>("--seed", "-1"); }),
            "--seed = '-1': not a valid integer");
  EXPECT_EQ(Message([] { ParseNumber<double>("--x", "abc"); }), "--x = 'abc': not a valid number");
  EXPECT_EQ(Message([] { ParseNumber<double>("--x", "nan"); }), "--x = 'nan': must be finite");
  EXPECT_EQ(Message([] { ParseNumber<double>("--x", "inf"); }), "--x = 'inf': must be finite");
  EXPECT_EQ(ParseInRange<int>("--n", "256", 1, 256), 256);
  EXPECT_EQ(Message([] { ParseInRange<int>("--n", "0", 1, 256); }),
            "--n = '0': must lie in [1, 256]");
  EXPECT_EQ(Message([] { ParseInRange<double>("--t", "0.01", 0.05, 3600.0); }),
            "--t = '0.01': must lie in [0.05, 3600]");
  EXPECT_TRUE(ParseOnOff("--render", "on"));
  EXPECT_FALSE(ParseOnOff("--render", "off"));
  EXPECT_EQ(Message([] { ParseOnOff("--render", "yes"); }), "--render = 'yes': must be on or off");
}

TEST(TypedValues, SplitKeepsEmptyParts) {
  EXPECT_EQ(SplitOn("a,,b,", ','), (std::vector<std::string>{"a", "", "b", ""}));
  EXPECT_EQ(SplitOn("", ','), std::vector<std::string>{""});
}

struct Settings {
  int port = 8080;
  double wait_s = 0.25;
  bool render = true;
  std::string host = "localhost";
  std::string folder;  // unset by default
  bool quiet = false;
};

OptionTable<Settings> Table() {
  return OptionTable<Settings>()
      .Integer("port", &Settings::port, 1, 65535, "TCP port")
      .Number("wait-s", &Settings::wait_s, 0.0, 10.0, "wait, s")
      .OnOff("render", &Settings::render, "draw")
      .Text("host", &Settings::host, "H", "address")
      .Text("folder", &Settings::folder, "DIR", "where")
      .Switch("quiet", &Settings::quiet, "no output");
}

TEST(OptionTable, HelpPrintsTheDefaultsItIsGiven) {
  const auto table = Table();
  const std::string help = table.Help(Settings{});
  EXPECT_NE(help.find("--port N         TCP port, in [1, 65535] (default 8080)\n"),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("--wait-s X       wait, s, in [0, 10] (default 0.25)\n"), std::string::npos);
  EXPECT_NE(help.find("--render on|off  draw (default on)\n"), std::string::npos) << help;
  EXPECT_NE(help.find("(default localhost)"), std::string::npos);
  EXPECT_NE(help.find("where\n"), std::string::npos);  // an empty default is not shown
  EXPECT_NE(help.find("--quiet  "), std::string::npos);
  Settings other;
  other.port = 9;
  other.render = false;
  const std::string changed = table.Help(other);
  EXPECT_NE(changed.find("(default 9)"), std::string::npos);
  EXPECT_NE(changed.find("draw (default off)"), std::string::npos);
}

TEST(OptionTable, AppliesKnownFlagsWithTheirRules) {
  const auto table = Table();
  Settings s;
  FlagReader r({"--port=99", "--wait-s", "1.5", "--render", "off", "--quiet", "--other"});
  std::vector<std::string> unknown;
  while (r.Next()) {
    if (!table.Apply(r, s)) unknown.push_back(r.flag());
  }
  EXPECT_EQ(s.port, 99);
  EXPECT_DOUBLE_EQ(s.wait_s, 1.5);
  EXPECT_FALSE(s.render);
  EXPECT_TRUE(s.quiet);
  EXPECT_EQ(unknown, std::vector<std::string>{"--other"});
  const auto apply = [&](std::vector<std::string> args) {
    return Message([&] {
      FlagReader reader(std::move(args));
      Settings t;
      while (reader.Next()) table.Apply(reader, t);
    });
  };
  EXPECT_EQ(apply({"--port", "0"}), "--port = '0': must lie in [1, 65535]");
  EXPECT_EQ(apply({"--host="}), "--host = '': must not be empty");
  EXPECT_EQ(apply({"--quiet=1"}), "--quiet takes no value");
  EXPECT_EQ(apply({"--wait-s"}), "--wait-s: missing value");
}

}  // namespace
}  // namespace subfdc::flags
