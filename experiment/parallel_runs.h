#pragma once
// The thread pool shared by both campaign paths: runs are taken in index order by the workers,
// results are stored by index (so they do not depend on the thread count), progress is reported
// after each run, and cancellation stops taking new runs.

#include <functional>
#include <optional>
#include <vector>

#include "detect/block_result.h"
#include "experiment/campaign.h"

namespace subfdc::experiment {

/// A worker: runs one planned run and fills the record and deciding margins of `run` (which
/// holds the plan's parameters), or returns false when it was cancelled midway. An exception
/// becomes the run's error; the campaign goes on.
using CampaignWorker = std::function<bool(const PlannedRun&, CampaignRun& run)>;

/// T^2_sum minus its threshold per group of a block (nullopt where the statistic is undefined):
/// CampaignRun::deciding_margins of the block that decided.
std::vector<std::optional<double>> DecidingMargins(
    const std::vector<detect::GroupBlockResult>& groups);

/// Runs `plan` on options.threads workers, each with the CampaignWorker that `make_worker` gives it
/// (its own workspace), and summarizes the finished runs. With options.calibration, the worker
/// that flew a run judges it (CampaignRun::residual_verdicts) before the run counts in
/// options.on_progress, and the result's residual summaries cover the runs of an uncancelled
/// campaign (a cancelled one keeps no verdicts); a plan with recovery is refused then
/// (std::invalid_argument). A run's exception, of any type, becomes its error; an exception of
/// make_worker or of options.on_progress stops the campaign and is rethrown once every worker
/// has stopped, and so is a judgement's, as std::runtime_error("run N, judged: ...") of the
/// lowest failing run.
CampaignResult RunInParallel(const std::vector<PlannedRun>& plan, const CampaignOptions& options,
                             const std::function<CampaignWorker()>& make_worker);

}  // namespace subfdc::experiment
