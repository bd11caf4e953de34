#include "experiment/parallel_runs.h"

#include <algorithm>
#include <atomic>
#include <mutex>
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
  std::vector<std::optional<CampaignRun>> finished(plan.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex progress_mutex;
  const auto cancelled = [&] {
    return options.cancel && options.cancel->load(std::memory_order_relaxed);
  };
  auto worker = [&] {
    const CampaignWorker worker_fn = make_worker();
    for (std::size_t i = next++; i < plan.size() && !cancelled(); i = next++) {
      CampaignRun run = plan[i].run;
      try {
        if (!worker_fn(plan[i], run)) break;
      } catch (const std::exception& e) {
        run.error = e.what();
      }
      finished[i] = std::move(run);
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (options.on_progress) options.on_progress(done, plan.size());
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(plan.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  CampaignResult result;
  result.planned_runs = plan.size();
  std::vector<detect::RunRecord> records;
  for (auto& run : finished) {
    if (!run) continue;
    if (run->error.empty()) records.push_back(run->record);
    result.runs.push_back(std::move(*run));
  }
  result.cancelled = result.runs.size() < plan.size();
  result.summary = detect::Summarize(records);
  return result;
}

}  // namespace subfdc::experiment
