#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace subfdc::cli {

/// `subfdc run`: one run of the basis and real vehicles with detection; prints the outcome and
/// writes samples, blocks and figures on request. Returns the exit status; throws on bad input or
/// failure (cli::RunCommand maps it).
int RunRunCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace subfdc::cli
