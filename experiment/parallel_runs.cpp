#include "experiment/parallel_runs.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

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
  std::vector<std::optional<CampaignRun>> finished(order.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex progress_mutex;
  const auto cancelled = [&] {
    return options.cancel && options.cancel->load(std::memory_order_relaxed);
  };
  // What fails outside a run (a worker's construction, the progress callback) stops the
  // campaign and is rethrown once every thread has stopped, instead of escaping its thread.
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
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

  std::vector<CampaignRun> runs;
  for (auto& run : finished) {
    if (run) runs.push_back(std::move(*run));
  }
  const std::size_t reached = runs.size();
  CampaignResult result = MergeCampaignShares(std::move(runs), plan.size());
  result.cancelled = reached < order.size();
  return result;
}

}  // namespace subfdc::experiment
