#pragma once
// Jobs the server holds: runs, campaigns, calibrations and evaluations, their state machine (queued
// -> running -> succeeded | failed | cancelled), what they produced, and the store that keeps a
// bounded number of finished ones (by count, estimated bytes and age) and, given a JobDatabase,
// writes every accepted job and every state change to it before anyone can see the change. Each job
// has its own mutex and a condition variable that streams wait on. Defined in job_views.cpp (the
// JSON documents), job_rows.cpp (database rows, server/job_rows.h), job_store.cpp (the store) and
// job_retention.cpp (memory estimates and the retention limits).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/calibration_json.h"
#include "api/campaign_json.h"
#include "experiment/campaign.h"
#include "experiment/run_experiment.h"
#include "server/job_database.h"
#include "server/judge_slot.h"

namespace subfdc::server {

enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
const char* ToString(JobState state);
inline bool IsFinal(JobState s) {
  return s != JobState::kQueued && s != JobState::kRunning;
}

using Clock = std::chrono::system_clock;

struct Job {
  Job(std::string id, std::string kind, std::string request_body)
      : id(std::move(id)), kind(std::move(kind)), request_body(std::move(request_body)) {}
  virtual ~Job() = default;

  const std::string id;
  const std::string kind;          ///< "run", "campaign", "calibration" or "evaluation".
  const std::string request_body;  ///< As posted (JSON text): what a restart parses again.
  /// Loaded from the database at start: its result documents are stored, but the in-memory
  /// result (samples, campaign runs) is regenerated only when a route needs it.
  bool restored = false;
  /// Held while a restored job's result is regenerated (server/restored_results.h), so it is
  /// regenerated once. Taken before `mutex`, never inside it.
  std::mutex regeneration;
  std::atomic<bool> cancel{false};

  mutable std::mutex mutex;
  std::condition_variable changed;  ///< Notified on every new block and state change.
  JobState state = JobState::kQueued;
  Clock::time_point created_at = Clock::now();
  std::optional<Clock::time_point> started_at, finished_at;
  std::string error;
  std::map<std::string, std::vector<std::uint8_t>> plots;  ///< Rendered PNGs by file name.
  /// The status document of a final job, serialized once (it no longer changes): status and
  /// list requests copy it instead of building and dumping the JSON again.
  std::string sealed_status;

  /// Estimated bytes held (for the retention limit); call with the mutex held.
  virtual std::size_t MemoryBytes() const = 0;
  /// The status document; call with the mutex held.
  virtual nlohmann::json StatusJson() const = 0;
  /// Turns the result into the documents the API serves from a finished job (kept after a
  /// restart); called once, on the final transition, with the mutex held.
  virtual void SealResults() = 0;
  /// The row of the database; call with the mutex held.
  virtual StoredJob ToStored() const;

 protected:
  nlohmann::json TimesJson() const;
  std::size_t PlotBytes() const;
};

struct RunJob : Job {
  RunJob(std::string id, experiment::RunRequest request, std::string request_body);
  experiment::RunRequest request;
  nlohmann::json request_json;
  std::vector<std::string> group_names;
  std::size_t samples_total = 0;
  std::atomic<std::size_t> samples_done{0};
  std::vector<std::string> block_lines;  ///< Each block's JSON, serialized, in block order.
  std::optional<detect::Detection> detection;
  std::shared_ptr<const experiment::RunResult> result;  ///< Once succeeded.
  /// Sealed documents: RunSummaryToJson (succeeded only), RecordToJson (succeeded only) and
  /// DetectionToJson; null before the final state.
  nlohmann::json summary_json, record_json, detection_json;
  /// detector.calibration_id of the request: the calibration whose methods also judge the run,
  /// kept while the run waits and runs, released when it is final.
  std::string calibration_id;
  std::shared_ptr<const experiment::Calibration> calibration;
  std::shared_ptr<JudgeSlot> judges;  ///< The calibration job's, likewise.
  /// The calibrated methods' verdicts (api::VerdictsToJson) once succeeded; null without a
  /// calibration_id.
  nlohmann::json residual_detection_json;

  std::size_t MemoryBytes() const override;
  nlohmann::json StatusJson() const override;
  void SealResults() override;
  StoredJob ToStored() const override;
  /// The last item of a block stream: {type: end, state, blocks, detection, record, error}.
  nlohmann::json StreamEndJson() const;
};

struct CampaignJob : Job {
  CampaignJob(std::string id, api::CampaignSpec spec, std::vector<experiment::PlannedRun> plan,
              std::string request_body);
  api::CampaignSpec spec;
  nlohmann::json request_json;
  std::vector<experiment::PlannedRun> plan;  ///< Released when the campaign starts.
  /// base.detector.calibration_id of the request, and that calibration while the campaign has
  /// not finished: its methods also judge every run.
  std::string calibration_id;
  std::shared_ptr<const experiment::Calibration> calibration;
  std::size_t runs_total = 0;
  std::atomic<std::size_t> runs_done{0};
  std::shared_ptr<const experiment::CampaignResult> result;  ///< Once succeeded or cancelled.
  /// Sealed documents: CampaignResultSummaryToJson (succeeded only), the runs done as a JSON
  /// array and as CSV (also partial ones, when cancelled or over the wall-time limit), and with a
  /// calibration its methods' verdicts per run (CampaignResidualRunsToJson, succeeded only).
  nlohmann::json summary_json;
  bool has_records = false;
  std::string records_json, records_csv, residual_records_json;

  /// Records the calibration the request names (also in request_json).
  void SetCalibrationId(const std::string& id);

  std::size_t MemoryBytes() const override;
  nlohmann::json StatusJson() const override;
  void SealResults() override;
  StoredJob ToStored() const override;
};

/// A calibration (experiment::Calibrate) of a scenario: its summary and its full model document.
struct CalibrationJob : Job {
  CalibrationJob(std::string id, api::CalibrationRequest request, std::string request_body);
  api::CalibrationRequest request;
  nlohmann::json request_json;
  std::string scenario_hash;  ///< api::ScenarioHash of the request's scenario.
  std::size_t runs_total = 0;
  std::atomic<std::size_t> runs_done{0};
  /// Once succeeded; for a restored job loaded from model_json on first need
  /// (server/restored_results.h).
  std::shared_ptr<const experiment::Calibration> calibration;
  /// Its judge for the runs and monitor requests it judges, kept between them.
  const std::shared_ptr<JudgeSlot> judges = std::make_shared<JudgeSlot>();
  /// Sealed documents (succeeded only): api::CalibrationSummaryToJson and the model, serialized.
  nlohmann::json summary_json;
  std::string model_json;

  std::size_t MemoryBytes() const override;
  nlohmann::json StatusJson() const override;
  void SealResults() override;
  StoredJob ToStored() const override;
};

/// An evaluation (experiment::Evaluate) of a finished calibration on fresh seeds.
struct EvaluationJob : Job {
  EvaluationJob(std::string id, api::EvaluationRequest request, std::string request_body);
  api::EvaluationRequest request;
  nlohmann::json request_json;
  std::size_t seeds_total = 0;
  std::atomic<std::size_t> seeds_done{0};
  /// The calibration it evaluates, held while queued or running (a DELETE of the calibration
  /// meanwhile does not pull it away), released when final.
  std::shared_ptr<const experiment::Calibration> calibration;
  std::shared_ptr<const experiment::Evaluation> result;  ///< Once succeeded, until sealed.
  /// Sealed documents (succeeded only): {methods: api::MethodSummariesToJson} and the runs
  /// as a JSON array and as CSV.
  nlohmann::json summary_json;
  std::string runs_json, runs_csv;

  std::size_t MemoryBytes() const override;
  nlohmann::json StatusJson() const override;
  void SealResults() override;
  StoredJob ToStored() const override;
};

/// A JSON document as the server sends it (invalid UTF-8 replaced, never a throw).
std::string DumpJson(const nlohmann::json& doc);

/// A block as its stream line ({type: block, ...}, api::BlockToJson), serialized; first updates
/// `detection` to the first block that decided a fault (detect::BlockDetector's rule).
std::string BlockLine(const detect::BlockResult& block, const std::vector<std::string>& group_names,
                      std::optional<detect::Detection>* detection);

/// A campaign's runs as the JSON array the records route serves (api::CampaignRunToJson each).
std::string RecordsJson(const std::vector<experiment::CampaignRun>& runs);

/// Called on every state change (logging, metrics); `from` is "" for a new job, `to` "" for a
/// removed one.
using TransitionListener =
    std::function<void(const Job& job, const std::string& from, const std::string& to)>;
/// Called for every finished job the retention limits remove, with the limit that removed it:
/// "count", "bytes" or "age".
using EvictionListener = std::function<void(const Job& job, const std::string& reason)>;

/// How many finished jobs the store keeps; the oldest finished go first, active jobs never.
struct RetentionLimits {
  std::size_t max_jobs = 64;
  std::size_t max_bytes = std::size_t{1} << 30;  ///< Estimated (Job::MemoryBytes).
  double max_age_s = 7 * 86400.0;                ///< Since the job finished.
};

class JobStore {
 public:
  /// `database` (may be null: nothing is stored) must outlive the store.
  JobStore(RetentionLimits limits, TransitionListener listener, JobDatabase* database = nullptr,
           EvictionListener on_evicted = {});

  /// Loads the database's jobs; those that were queued or running when the last server stopped
  /// become failed, "interrupted by restart". Returns how many were interrupted. Call once,
  /// before any job is added.
  int Restore();

  /// `request_body` is the request as posted (kept for a restart). Throws StorageError when the
  /// job cannot be stored (it is then not added: nothing is accepted that a restart would lose).
  std::shared_ptr<RunJob> AddRun(experiment::RunRequest request, std::string request_body = "{}");
  std::shared_ptr<CampaignJob> AddCampaign(api::CampaignSpec spec,
                                           std::vector<experiment::PlannedRun> plan,
                                           std::string request_body = "{}");
  std::shared_ptr<CalibrationJob> AddCalibration(api::CalibrationRequest request,
                                                 std::string request_body);
  std::shared_ptr<EvaluationJob> AddEvaluation(api::EvaluationRequest request,
                                               std::shared_ptr<const experiment::Calibration> c,
                                               std::string request_body);
  std::shared_ptr<Job> Find(const std::string& id) const;
  /// Newest first.
  std::vector<std::shared_ptr<Job>> List(const std::string& kind) const;
  /// Removes a job (finished ones only); false if absent or still active.
  bool Remove(const std::string& id);
  /// Forgets a job that was never queued (the pool refused it).
  void Discard(const std::string& id);

  /// Sets the state (and times), notifies waiters and the listener, and on a final state applies
  /// the retention limits.
  void Transition(Job& job, JobState to, const std::string& error = "");
  /// Transition only if the job is in state `from` (atomically); returns whether it was.
  bool TransitionFrom(Job& job, JobState from, JobState to, const std::string& error = "");
  /// Re-applies the retention limits (after a job grew, e.g. a cached plot; and periodically, as
  /// jobs age).
  void Enforce();

  JobDatabase* database() const { return database_; }

  /// Asks every active job to stop.
  void CancelAll();
  std::size_t CountActive() const;

 private:
  /// Writes the job's row (with its mutex held, so a state is on disk before it is visible to
  /// other threads). Throws StorageError.
  void Persist(const Job& job);
  /// Persist, but a failure is logged and the job goes on in memory (a state change cannot be
  /// refused once the work is done).
  void PersistOrLog(const Job& job);
  void Insert(const std::shared_ptr<Job>& job);
  void Unstore(const std::string& id);

  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::vector<std::string> order_;  ///< Ids, oldest first.
  std::uint64_t next_run_ = 1, next_campaign_ = 1, next_calibration_ = 1, next_evaluation_ = 1;
  RetentionLimits limits_;
  TransitionListener listener_;
  JobDatabase* database_;
  EvictionListener on_evicted_;
};

}  // namespace subfdc::server
