#pragma once
// What a worker thread does with a job: run the experiment (experiment::RunExperiment,
// RunCampaign, Calibrate or Evaluate) and publish its progress, blocks and result into the job as
// they come.

#include "server/jobs.h"
#include "server/metrics.h"

namespace subfdc::server {

/// Runs a queued run to its final state: succeeded, cancelled when job.cancel is set, failed on
/// an error or when it takes more than `max_wall_s` seconds.
void ExecuteRun(RunJob& job, double max_wall_s, experiment::BasisCache& basis_cache,
                JobStore& store, Metrics& metrics);

/// Runs a queued campaign on `threads` threads to its final state (the same rules), keeping a
/// recorded basis run of at most `max_basis_record_bytes` (CampaignOptions).
void ExecuteCampaign(CampaignJob& job, int threads, double max_wall_s,
                     std::size_t max_basis_record_bytes, JobStore& store, Metrics& metrics);

/// Runs a queued calibration (experiment::Calibrate) on `threads` threads (the same rules),
/// keeping at most `max_kept_residual_bytes` of its model runs' residuals for its second pass.
void ExecuteCalibration(CalibrationJob& job, int threads, double max_wall_s,
                        std::size_t max_kept_residual_bytes, JobStore& store, Metrics& metrics);

/// Runs a queued evaluation (experiment::Evaluate) on `threads` threads (the same rules).
void ExecuteEvaluation(EvaluationJob& job, int threads, double max_wall_s, JobStore& store,
                       Metrics& metrics);

}  // namespace subfdc::server
