#include "server/restored_results.h"

#include <limits>

#include "api/results_json.h"

namespace subfdc::server {

namespace {

// Whether the job needs regenerating: restored, succeeded, and not done yet. With the mutex held.
bool NeedsRegeneration(const Job& job, bool has_result) {
  return job.restored && job.state == JobState::kSucceeded && !has_result;
}

}  // namespace

std::shared_ptr<const experiment::RunResult> RunResultOf(RunJob& job) {
  std::lock_guard<std::mutex> once(job.regeneration);
  std::vector<std::string> stored;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (!NeedsRegeneration(job, job.result != nullptr)) return job.result;
    stored = job.block_lines;
  }
  std::vector<std::string> lines;
  std::optional<detect::Detection> detection;
  const auto group_names = api::GroupNames(job.request.detector);
  experiment::RunOptions options;
  options.on_block = [&](const detect::BlockResult& block) {
    lines.push_back(BlockLine(block, group_names, &detection));
  };
  auto result =
      std::make_shared<experiment::RunResult>(experiment::RunExperiment(job.request, options));
  if (lines != stored) {
    throw RegenerationError("run " + job.id + " regenerated from its request gives " +
                            std::to_string(lines.size()) + " blocks unlike the " +
                            std::to_string(stored.size()) +
                            " stored ones: this build cannot serve its samples or plots");
  }
  std::lock_guard<std::mutex> lock(job.mutex);
  job.result = std::move(result);
  return job.result;
}

std::shared_ptr<const experiment::Calibration> CalibrationOf(CalibrationJob& job) {
  std::lock_guard<std::mutex> once(job.regeneration);
  std::string model;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (job.state != JobState::kSucceeded) return nullptr;
    if (!NeedsRegeneration(job, job.calibration != nullptr)) return job.calibration;
    model = job.model_json;
  }
  std::shared_ptr<const experiment::Calibration> calibration;
  try {
    calibration = std::make_shared<const experiment::Calibration>(
        api::ModelToCalibration(nlohmann::json::parse(model)));
  } catch (const std::exception& e) {
    throw RegenerationError("calibration " + job.id +
                            " cannot be read back from its stored model: " + e.what());
  }
  std::lock_guard<std::mutex> lock(job.mutex);
  job.calibration = std::move(calibration);
  return job.calibration;
}

std::shared_ptr<const experiment::CampaignResult> CampaignResultOf(
    CampaignJob& job, int threads, std::size_t max_basis_record_bytes) {
  std::lock_guard<std::mutex> once(job.regeneration);
  std::string stored;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (job.state != JobState::kSucceeded) return nullptr;
    if (!NeedsRegeneration(job, job.result != nullptr)) return job.result;
    stored = job.records_json;
  }
  experiment::CampaignOptions options;
  options.threads = threads;
  options.max_basis_record_bytes = max_basis_record_bytes;
  auto result = std::make_shared<experiment::CampaignResult>(experiment::RunCampaign(
      api::PlanCampaign(job.spec, std::numeric_limits<std::size_t>::max()), options));
  if (RecordsJson(result->runs) != stored) {
    throw RegenerationError("campaign " + job.id +
                            " regenerated from its request gives other records than the stored "
                            "ones: this build cannot serve its plot");
  }
  std::lock_guard<std::mutex> lock(job.mutex);
  job.result = std::move(result);
  return job.result;
}

}  // namespace subfdc::server
