#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace subfdc::cli {

/// `subfdc recovery-report`: the paper's jams at 250 s flown with and without the reconfigured
/// autopilot (delays, speeds, a wrong class) and the bow planes' authority by speed, written to
/// docs/recovery.md.
int RunRecoveryReportCommand(const std::vector<std::string>& args, std::ostream& out,
                             std::ostream& err);

}  // namespace subfdc::cli
