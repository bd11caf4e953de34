#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace subfdc::cli {

/// `subfdc monitor`: the block T² detector (detect::DetectAll) on a basis CSV and a new-data CSV
/// the user brings. `args` are the arguments after "monitor". Writes results to `out` (and to the
/// --rows-out file), messages to `err`. Returns 0 on success (whether or not a fault was detected);
/// throws on bad input or flags (cli::RunCommand: exit status 2) or an internal error (1).
int RunMonitorCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// The --help text of the monitor command.
std::string MonitorUsage();

}  // namespace subfdc::cli
