// subfdc: command-line entry point; each command lives in its own <name>_command.cpp.
#include <iostream>
#include <string>
#include <vector>

#include "cli/monitor_command.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const std::string usage =
      "usage: subfdc <command> [options]\n\ncommands:\n"
      "  monitor   run the T^2 detector on your own basis and new-data CSV files\n\n"
      "`subfdc <command> --help` describes a command.\n";
  if (args.empty()) {
    std::cerr << usage;
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << usage;
    return 0;
  }
  if (args[0] == "monitor") {
    return subfdc::cli::RunMonitorCommand({args.begin() + 1, args.end()}, std::cout, std::cerr);
  }
  std::cerr << "subfdc: unknown command \"" << args[0] << "\"\n" << usage;
  return 2;
}
