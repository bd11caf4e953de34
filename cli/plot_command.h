#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace subfdc::cli {

/// `subfdc plot FIGURE`: renders a figure from the CSV files that `subfdc run` (samples,
/// blocks) and the campaign commands (records) write. Returns the exit status;
/// throws on bad input or failure (cli::RunCommand maps it).
int RunPlotCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace subfdc::cli
