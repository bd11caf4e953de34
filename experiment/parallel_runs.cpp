#include "experiment/parallel_runs.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "experiment/campaign_verdicts.h"
#include "experiment/robust_evaluation.h"
#include "experiment/sweep_shape.h"

namespace subfdc::experiment {

std::vector<std::optional<double>> DecidingMargins(
    const std::vector<detect::GroupBlockResult>& groups) {
  std::vector<std::optional<double>> margins;
  margins.reserve(groups.size());
  for (const auto& g : groups) {
    margins.push_back(g.t2_sum && g.threshold ? std::optional<double>(*g.t2_sum - *g.threshold)
                                              : std::nullopt);
  }
  return margins;
}

namespace {

// The calibrated methods' verdicts on the real vehicle of `planned` (its noise seed and faults on
// the calibrated scenario), without the paper's, which is the run's own record. A
// std::exception of the judgement is rethrown as std::runtime_error("run N, judged: ...").
std::vector<MethodVerdict> Judge(const CalibrationJudge& judge, const PlannedRun& planned) {
  std::vector<MethodVerdict> verdicts;
  try {
    verdicts = judge.JudgeRun(planned.request.scenario.noise_seed, planned.request.scenario.faults);
  } catch (const std::exception& e) {
    throw std::runtime_error("run " + std::to_string(planned.run.index) + ", judged: " + e.what());
  }
  verdicts.pop_back();
  return verdicts;
}

// A campaign whose recovery switches the real vehicle's controller cannot be judged: the
// calibrated methods fly the real vehicle without the switch.
void RefuseRecoveryWithCalibration(const std::vector<PlannedRun>& plan,
                                   const CampaignOptions& options) {
  if (options.calibration && PlanHasRecovery(plan)) {
    throw std::invalid_argument(
        "recovery.enabled = 1: a campaign judged by a calibration does not apply recovery (its "
        "methods judge the real vehicle without the switch)");
  }
}

}  // namespace

CampaignResult RunInParallel(const std::vector<PlannedRun>& plan, const CampaignOptions& options,
                             const std::function<CampaignWorker()>& make_worker) {
  std::vector<std::size_t> order;  // Positions in the plan to run, ascending.
  if (options.only_runs) {
    order = *options.only_runs;
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (order[i] >= plan.size() || (i > 0 && order[i] <= order[i - 1])) {
        throw std::invalid_argument(
            "only_runs[" + std::to_string(i) + "] = " + std::to_string(order[i]) +
            ": must be ascending and below the plan's " + std::to_string(plan.size()) + " runs");
      }
    }
  } else {
    order.resize(plan.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
  }
  RefuseRecoveryWithCalibration(plan, options);
  // Each run is judged by the worker that flew it, before it counts as done; every run shares one
  // judge (the basis and the posteriors).
  std::optional<CalibrationJudge> judge;
  if (options.calibration && !order.empty()) {
    judge.emplace(*options.calibration, plan.front().request.detector);
  }
  std::vector<std::optional<CampaignRun>> finished(order.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex progress_mutex;
  const auto cancelled = [&] {
    return options.cancel && options.cancel->load(std::memory_order_relaxed);
  };
  // What fails outside a run (a worker's construction, a judgement, the progress callback) stops
  // the campaign and is rethrown once every thread has stopped, instead of escaping its thread.
  // Of failed judgements, the lowest run's is rethrown: runs are taken in order and each one taken
  // is finished, so that is the lowest failing run of the plan whatever the threads and timing.
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::exception_ptr judge_failure;
  std::size_t judge_failure_at = order.size();
  auto worker = [&] {
    try {
      const CampaignWorker worker_fn = make_worker();
      for (std::size_t i = next++; i < order.size() && !cancelled() && !failed; i = next++) {
        const PlannedRun& planned = plan[order[i]];
        CampaignRun run = planned.run;
        try {
          if (!worker_fn(planned, run)) break;
        } catch (const std::exception& e) {
          run.error = e.what();
        } catch (...) {
          run.error = "an exception not derived from std::exception";
        }
        if (judge && run.error.empty()) {
          try {
            run.residual_verdicts = Judge(*judge, planned);
          } catch (...) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            failed = true;
            if (i < judge_failure_at) {
              judge_failure_at = i;
              judge_failure = std::current_exception();
            }
            break;
          }
        }
        finished[i] = std::move(run);
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;
        if (options.on_progress) options.on_progress(done, order.size());
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!failed.exchange(true)) failure = std::current_exception();
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(order.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (judge_failure) std::rethrow_exception(judge_failure);

  std::vector<CampaignRun> runs;
  for (auto& run : finished) {
    if (run) runs.push_back(std::move(*run));
  }
  const std::size_t reached = runs.size();
  CampaignResult result = MergeCampaignShares(std::move(runs), plan.size());
  result.cancelled = reached < order.size();
  if (options.calibration) {
    // A cancelled campaign has no residual section, as it has no summary of the runs not reached.
    if (result.cancelled) {
      for (auto& run : result.runs) run.residual_verdicts.clear();
    } else {
      SummarizeResidualVerdicts(*options.calibration, plan, result);
    }
  }
  return result;
}

}  // namespace subfdc::experiment
