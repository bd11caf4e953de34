// subfdc: command-line entry point; each command lives in its own <name>_command.cpp and throws
// what goes wrong; RunCommand (cli/command_status.h) turns it into the exit status and message.
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli/calibrate_command.h"
#include "cli/campaign_command.h"
#include "cli/command_status.h"
#include "cli/evaluate_command.h"
#include "cli/monitor_command.h"
#include "cli/plot_command.h"
#include "cli/recovery_report_command.h"
#include "cli/reproduce_command.h"
#include "cli/robust_report_command.h"
#include "cli/run_command.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const std::string usage =
      "usage: subfdc <command> [options]\n\ncommands:\n"
      "  run          one run of the paper's maneuver with a fault, noise and the T^2 detector\n"
      "  sweep        a fault-time sweep (the paper's B.1 and B.2)\n"
      "  study        a parameter study (the paper's Fig. 4)\n"
      "  noise-study  runs under measurement noise (the paper's Section 3.C)\n"
      "  plot         a figure from the CSV that run, sweep or study wrote\n"
      "  monitor      the T^2 detector on your own basis and new-data CSV files\n"
      "  reproduce    every experiment of the paper, written to docs/reproduction.md\n"
      "  calibrate    calibrate the residual detectors on no-fault runs; write the model\n"
      "  evaluate     calibrate the residual detectors and evaluate them beside the paper's\n"
      "  robust-report  every documented case of evaluate, written to docs/robust-detection.md\n"
      "  recovery-report  jams flown with the reconfigured autopilot, written to "
      "docs/recovery.md\n\n"
      "`subfdc <command> --help` describes a command.\n";
  if (args.empty()) {
    std::cerr << usage;
    return 2;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << usage;
    return 0;
  }
  namespace cli = subfdc::cli;
  std::ostream& out = std::cout;
  std::ostream& err = std::cerr;
  const auto campaign = [&] { return cli::RunCampaignCommand(command, rest, out, err); };
  const std::map<std::string, std::function<int()>> commands = {
      {"run", [&] { return cli::RunRunCommand(rest, out, err); }},
      {"sweep", campaign},
      {"study", campaign},
      {"noise-study", campaign},
      {"plot", [&] { return cli::RunPlotCommand(rest, out, err); }},
      {"monitor", [&] { return cli::RunMonitorCommand(rest, out, err); }},
      {"reproduce", [&] { return cli::RunReproduceCommand(rest, out, err); }},
      {"calibrate", [&] { return cli::RunCalibrateCommand(rest, out, err); }},
      {"evaluate", [&] { return cli::RunEvaluateCommand(rest, out, err); }},
      {"robust-report", [&] { return cli::RunRobustReportCommand(rest, out, err); }},
      {"recovery-report", [&] { return cli::RunRecoveryReportCommand(rest, out, err); }},
  };
  const auto found = commands.find(command);
  if (found == commands.end()) {
    err << "subfdc: unknown command \"" << command << "\"\n" << usage;
    return 2;
  }
  // The only catch: what a command throws becomes its exit status and message here.
  return cli::RunCommand(command, err, found->second);
}
