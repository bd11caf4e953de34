#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace subfdc::cli {

/// `subfdc sweep`, `subfdc study` and `subfdc noise-study`: the paper's campaigns. `command`
/// is one of "sweep", "study", "noise-study". Returns the exit status.
int RunCampaignCommand(const std::string& command, const std::vector<std::string>& args,
                       std::ostream& out, std::ostream& err);

}  // namespace subfdc::cli
