#pragma once
// What a worker thread does with a job: run the experiment (experiment::RunExperiment or
// RunCampaign) and publish its progress, blocks and result into the job as they come.

#include "server/jobs.h"
#include "server/metrics.h"

namespace subfdc::server {

/// Runs a queued run to its final state (succeeded, failed, or cancelled when job.cancel is set).
void ExecuteRun(RunJob& job, JobStore& store, Metrics& metrics);

/// Runs a queued campaign on `threads` threads to its final state.
void ExecuteCampaign(CampaignJob& job, int threads, JobStore& store, Metrics& metrics);

}  // namespace subfdc::server
