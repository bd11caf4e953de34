#pragma once
// The thread pool shared by both campaign paths: runs are taken in index order by the workers,
// results are stored by index (so they do not depend on the thread count), progress is reported
// after each run, and cancellation stops taking new runs.

#include <functional>
#include <optional>
#include <vector>

#include "experiment/campaign.h"

namespace subfdc::experiment {

/// A worker: runs one planned run and returns its record, or nullopt when it was cancelled midway.
/// An exception becomes the run's error; the campaign goes on.
using CampaignWorker = std::function<std::optional<detect::RunRecord>(const PlannedRun&)>;

/// Runs `plan` on options.threads workers, each with the CampaignWorker that `make_worker` gives it
/// (its own workspace), and summarizes the finished runs.
CampaignResult RunInParallel(const std::vector<PlannedRun>& plan, const CampaignOptions& options,
                             const std::function<CampaignWorker()>& make_worker);

}  // namespace subfdc::experiment
