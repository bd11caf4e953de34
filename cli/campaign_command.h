#pragma once
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "experiment/campaign.h"

namespace subfdc::cli {

/// Where a campaign command's runs execute: by default the whole plan in this process
/// (experiment::RunCampaign on --threads threads); subfdc-mpi spreads it over MPI processes.
struct CampaignExecution {
  /// Runs the plan (every process gets the same one, planned from the same flags) and returns
  /// the whole result in the one process that writes the outputs, nullopt in the others.
  std::function<std::optional<experiment::CampaignResult>(
      const std::vector<experiment::PlannedRun>& plan, const experiment::CampaignOptions& options)>
      run;
  int processes = 1;  ///< For the wall-time line: processes of --threads threads each.
  /// When set, appended to the wall-time line after the runs (what travelled between processes).
  std::function<std::string()> detail;
};

/// `subfdc sweep`, `subfdc study` and `subfdc noise-study`: the paper's campaigns. `command`
/// is one of "sweep", "study", "noise-study". `execution` runs the plan (nullptr: in this
/// process). Returns the exit status; throws on bad input or failure (cli::RunCommand maps it).
int RunCampaignCommand(const std::string& command, const std::vector<std::string>& args,
                       std::ostream& out, std::ostream& err,
                       const CampaignExecution* execution = nullptr);

}  // namespace subfdc::cli
