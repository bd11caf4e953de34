#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace subfdc::cli {

/// `subfdc reproduce`: runs every experiment of the paper (B.1, B.2, the Fig. 4 study, the
/// Section 3.C noise study) and writes docs/reproduction.md with the paper's figures beside ours.
int RunReproduceCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace subfdc::cli
