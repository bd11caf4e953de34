#include "server/job_runner.h"

#include "api/calibration_json.h"
#include "api/results_json.h"
#include "experiment/parallel_for.h"
#include "experiment/robust_evaluation.h"

namespace subfdc::server {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Cancels the job once it has run longer than the wall-time limit, and remembers that it did.
struct WallClockLimit {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double max_s;
  std::atomic<bool> exceeded{false};

  void Check(Job& job) {
    if (!exceeded && SecondsSince(start) > max_s) {
      exceeded = true;
      job.cancel = true;
    }
  }
  std::string Error() const {
    return "took longer than max_job_wall_s = " + api::FormatNumber(max_s) + " s";
  }
};

// The final state of a job that RunExperiment/RunCampaign returned from.
void Finish(Job& job, bool cancelled, const WallClockLimit& limit, JobStore& store) {
  if (cancelled && limit.exceeded) {
    store.Transition(job, JobState::kFailed, limit.Error());
  } else {
    store.Transition(job, cancelled ? JobState::kCancelled : JobState::kSucceeded,
                     cancelled ? "cancelled" : "");
  }
}

// Threads, cancel flag and progress of a job that runs many simulations: each progress report
// stores the count done in `done`, applies the wall-time limit and wakes the job's waiters.
template <typename Options>
Options ParallelOptions(Job& job, std::atomic<std::size_t>& done, WallClockLimit& limit,
                        int threads) {
  Options options;
  options.threads = threads;
  options.cancel = &job.cancel;
  options.on_progress = [&job, &done, &limit](std::size_t finished, std::size_t) {
    done = finished;
    limit.Check(job);
    job.changed.notify_all();
  };
  return options;
}

}  // namespace

void ExecuteRun(RunJob& job, double max_wall_s, experiment::BasisCache& basis_cache,
                JobStore& store, Metrics& metrics) {
  // A job cancelled while it waited is final already.
  if (!store.TransitionFrom(job, JobState::kQueued, JobState::kRunning)) return;
  WallClockLimit limit{std::chrono::steady_clock::now(), max_wall_s};
  experiment::RunOptions options;
  options.keep_samples = true;
  options.cancel = &job.cancel;
  options.basis_cache = &basis_cache;
  options.on_sample = [&job, &limit](const sim::Sample&) {
    ++job.samples_done;
    limit.Check(job);
  };
  options.on_block = [&job](const detect::BlockResult& block) {
    {
      std::lock_guard<std::mutex> lock(job.mutex);
      job.block_lines.push_back(BlockLine(block, job.group_names, &job.detection));
    }
    job.changed.notify_all();
  };
  try {
    auto result =
        std::make_shared<experiment::RunResult>(experiment::RunExperiment(job.request, options));
    const bool cancelled = result->cancelled;
    nlohmann::json verdicts;
    if (!cancelled && job.calibration) {
      // The calibrated methods judge the same real vehicle: the run's faults and noise seed on
      // the calibrated scenario (the route checked that the two agree by their hash).
      // A new kept judge counts towards the retained memory.
      const auto judge =
          job.judges->Get(job.calibration, job.request.detector, [&store] { store.Enforce(); });
      verdicts = api::VerdictsToJson(
          api::VerdictMethodNames(*job.calibration),
          judge->JudgeRun(job.request.scenario.noise_seed, job.request.scenario.faults));
    }
    {
      std::lock_guard<std::mutex> lock(job.mutex);
      job.detection = result->detection;
      job.residual_detection_json = std::move(verdicts);
      if (!cancelled) job.result = std::move(result);
    }
    metrics.ObserveRunSeconds(SecondsSince(limit.start));
    Finish(job, cancelled, limit, store);
  } catch (const std::exception& e) {
    store.Transition(job, JobState::kFailed, e.what());
  }
}

void ExecuteCampaign(CampaignJob& job, int threads, double max_wall_s,
                     std::size_t max_basis_record_bytes, JobStore& store, Metrics& metrics) {
  // A job cancelled while it waited is final already.
  if (!store.TransitionFrom(job, JobState::kQueued, JobState::kRunning)) return;
  WallClockLimit limit{std::chrono::steady_clock::now(), max_wall_s};
  std::vector<experiment::PlannedRun> plan;
  std::shared_ptr<const experiment::Calibration> calibration;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    plan.swap(job.plan);
    calibration = job.calibration;
  }
  auto options = ParallelOptions<experiment::CampaignOptions>(job, job.runs_done, limit, threads);
  options.calibration = calibration.get();
  options.max_basis_record_bytes = max_basis_record_bytes;
  try {
    auto result = std::make_shared<experiment::CampaignResult>(
        experiment::RunCampaign(std::move(plan), options));
    const bool cancelled = result->cancelled;
    {
      std::lock_guard<std::mutex> lock(job.mutex);
      job.result = std::move(result);
    }
    metrics.ObserveRunSeconds(SecondsSince(limit.start));
    Finish(job, cancelled, limit, store);
  } catch (const std::exception& e) {
    store.Transition(job, JobState::kFailed, e.what());
  }
}

namespace {

// The final state of a calibration or evaluation after `work` returned or threw.
void RunCancellable(Job& job, const WallClockLimit& limit, JobStore& store, Metrics& metrics,
                    const std::function<void()>& work) {
  try {
    work();
    metrics.ObserveRunSeconds(SecondsSince(limit.start));
    Finish(job, false, limit, store);
  } catch (const experiment::Cancelled&) {
    Finish(job, true, limit, store);
  } catch (const std::exception& e) {
    store.Transition(job, JobState::kFailed, e.what());
  }
}

}  // namespace

void ExecuteCalibration(CalibrationJob& job, int threads, double max_wall_s,
                        std::size_t max_kept_residual_bytes, JobStore& store, Metrics& metrics) {
  if (!store.TransitionFrom(job, JobState::kQueued, JobState::kRunning)) return;
  WallClockLimit limit{std::chrono::steady_clock::now(), max_wall_s};
  auto options =
      ParallelOptions<experiment::CalibrationOptions>(job, job.runs_done, limit, threads);
  options.max_kept_residual_bytes = max_kept_residual_bytes;
  RunCancellable(job, limit, store, metrics, [&] {
    auto calibration = std::make_shared<const experiment::Calibration>(
        experiment::Calibrate(job.request.scenario, job.request.settings, options));
    std::lock_guard<std::mutex> lock(job.mutex);
    job.calibration = std::move(calibration);
  });
}

void ExecuteEvaluation(EvaluationJob& job, int threads, double max_wall_s, JobStore& store,
                       Metrics& metrics) {
  if (!store.TransitionFrom(job, JobState::kQueued, JobState::kRunning)) return;
  WallClockLimit limit{std::chrono::steady_clock::now(), max_wall_s};
  const auto options =
      ParallelOptions<experiment::EvaluationOptions>(job, job.seeds_done, limit, threads);
  RunCancellable(job, limit, store, metrics, [&] {
    std::shared_ptr<const experiment::Calibration> calibration;
    {
      std::lock_guard<std::mutex> lock(job.mutex);
      calibration = job.calibration;
    }
    auto result = std::make_shared<const experiment::Evaluation>(
        experiment::Evaluate(*calibration, job.request.settings, options));
    std::lock_guard<std::mutex> lock(job.mutex);
    job.result = std::move(result);
  });
}

}  // namespace subfdc::server
