#pragma once
// The summary of the calibrated methods' verdicts over a campaign's judged runs: made by every
// campaign with CampaignOptions::calibration, and again over a campaign whose runs were judged in
// shares (CampaignOptions::only_runs, one share per process) and merged (MergeCampaignShares,
// which keeps each run's verdicts but does not summarize them).

#include <vector>

#include "experiment/campaign.h"

namespace subfdc::experiment {

/// Fills result.residual_methods (the calibration's method names, in its order) and
/// result.residual_summaries (SummarizeEvaluation over the verdicts of the runs without error,
/// each with the noise seed of plan[run.index]): what RunCampaign gives for the whole plan with
/// CampaignOptions::calibration. Throws std::invalid_argument for a run index outside the plan.
void SummarizeResidualVerdicts(const Calibration& calibration, const std::vector<PlannedRun>& plan,
                               CampaignResult& result);

}  // namespace subfdc::experiment
