#pragma once
// The in-memory result of a finished job, for the routes that need more than the stored
// documents (samples, plots). A job of this process has it; a job restored from the database is
// regenerated from its request (runs and campaigns are deterministic, bit for bit) once, on first
// need, and used only if what it produces equals what was stored: the block lines of a run, the
// records of a campaign. So a restart never serves samples that disagree with the detection the
// client already saw.

#include <memory>
#include <stdexcept>

#include "server/jobs.h"

namespace subfdc::server {

/// The regenerated result differs from the stored one (another build, another machine).
class RegenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The result of a succeeded run; nullptr before (or without) success. Throws RegenerationError.
std::shared_ptr<const experiment::RunResult> RunResultOf(RunJob& job);

/// The calibration of a succeeded calibration job; a restored one is read from its stored model
/// (api::ModelToCalibration) once, on first need. nullptr before (or without) success. Throws
/// RegenerationError when the stored model does not read back.
std::shared_ptr<const experiment::Calibration> CalibrationOf(CalibrationJob& job);

/// The result of a succeeded campaign, regenerated on `threads` threads if need be; nullptr
/// before (or without) success. Throws RegenerationError.
std::shared_ptr<const experiment::CampaignResult> CampaignResultOf(
    CampaignJob& job, int threads, std::size_t max_basis_record_bytes);

}  // namespace subfdc::server
