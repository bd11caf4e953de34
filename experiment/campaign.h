#pragma once
// Campaigns of the paper's Section 3: many independent runs of one base request, each changing
// one thing, on a pool of threads. Results are stored by run index, so they do not depend on the
// number of threads or on scheduling.
//   Fault-time sweep (B.1, B.2): one jam per fault time, first..last by step.
//   Parameter study (Fig. 4): a grid of n_var x (n_obsv - n_var) x alpha at one fault time.
//   Noise study (3.C): N noise seeds for a stern plane jam, a rudder jam and no fault.
// With a calibration (experiment/residual_detection.h) every run is also judged by the
// calibrated residual methods, beside the paper's detector.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "detect/campaign_statistics.h"
#include "experiment/robust_evaluation.h"
#include "experiment/run_experiment.h"

namespace subfdc::experiment {

/// Limits on one campaign, so a request cannot ask for unbounded work.
inline constexpr std::size_t kMaxCampaignRuns = 100000;

struct FaultTimeSweep {
  sim::FaultKind kind = sim::FaultKind::kSternPlaneJam;
  double first_fault_s = 50.0;
  double last_fault_s = 600.0;
  double step_s = 0.25;

  /// Fault times first, first + step, ..., up to last (inclusive within 1e-9 s).
  std::vector<double> FaultTimes() const;
};

struct ParameterStudy {
  sim::FaultKind kind = sim::FaultKind::kSternPlaneJam;
  double fault_time_s = 250.0;
  std::vector<int> n_var = {1, 2};
  std::vector<int> n_obsv_minus_n_var = {10, 15, 20, 25, 30, 40, 60};
  std::vector<double> alpha = {0.05, 0.01};
};

struct NoiseStudy {
  int seeds = 10;
  std::uint64_t first_seed = 1;
  double fault_time_s = 250.0;
  /// The cases run for every seed; nullopt is the no-fault case.
  std::vector<std::optional<sim::FaultKind>> cases = {sim::FaultKind::kSternPlaneJam,
                                                      sim::FaultKind::kRudderJam, std::nullopt};
};

/// One run of a campaign: what it varied, and its record.
struct CampaignRun {
  std::size_t index = 0;
  std::optional<sim::FaultKind> fault_kind;
  std::optional<double> fault_time_s;
  int n_var = 0;  ///< 0 with parallel analysis.
  int n_obsv = 0;
  double alpha = 0.0;
  std::optional<std::uint64_t> noise_seed;
  detect::RunRecord record;
  /// At the block that decided, per group in the detector's order: T^2_sum minus its threshold
  /// (nullopt where the group's statistic is undefined). Empty without a detection.
  std::vector<std::optional<double>> deciding_margins;
  std::string error;  ///< Non-empty when this run failed (the campaign goes on).
  /// With CampaignOptions::calibration: each calibrated method's verdict on the same real
  /// vehicle (CalibrationJudge::JudgeRun with the run's noise seed and faults), in the
  /// calibration's method order. Empty without a calibration and for a failed run.
  std::vector<MethodVerdict> residual_verdicts;
  /// With recovery enabled in the run's scenario: its recovery section (RunResult::recovery).
  std::optional<RecoveryOutcome> recovery;
};

struct CampaignResult {
  std::vector<CampaignRun> runs;  ///< In index order; runs not reached when cancelled are absent.
  detect::CampaignSummary summary;
  bool cancelled = false;
  std::size_t planned_runs = 0;
  /// With CampaignOptions::calibration: its method names and, per method, the summary of its
  /// verdicts over the runs (SummarizeEvaluation: no-fault runs give the false alarms, each jam
  /// kind its outcomes and delays; a campaign has no "unseen" category, every jam counts).
  std::vector<std::string> residual_methods;
  std::vector<MethodSummary> residual_summaries;
  /// When some run has a recovery section: their figures (SummarizeRecovery over the runs
  /// without error).
  std::optional<RecoverySummary> recovery;
  /// The naive path read the runs' shared basis from one recorded run (RunCampaignNaive).
  bool basis_recorded = false;
};

struct CampaignOptions {
  int threads = 2;
  /// Called after each finished run with (finished, total), from worker threads, serialized.
  std::function<void(std::size_t, std::size_t)> on_progress;
  const std::atomic<bool>* cancel = nullptr;
  /// When set, every run is also judged by this calibration's methods, by the worker that flew
  /// it and before on_progress counts it: the judgement flies the whole run with the twin and is
  /// most of the campaign's time, since the paper detector's runs stop at their detection. The
  /// plan's scenarios must be the calibrated one apart from faults and noise seed: the caller
  /// checks that (api::ScenarioHash), since the verdicts fly the calibrated scenario.
  const Calibration* calibration = nullptr;
  /// When set, only these runs of the plan (positions in it, strictly ascending) run: one
  /// process's share of a campaign spread over several. The result holds only them
  /// (planned_runs is still the plan's size, cancelled means a share's run was not reached),
  /// its summaries cover only them, and on_progress counts against their number;
  /// MergeCampaignShares summarizes the whole. The plan is still checked and prepared whole,
  /// so a share's records equal those of the same runs in the whole campaign.
  std::optional<std::vector<std::size_t>> only_runs = std::nullopt;
  /// The largest recorded basis run (sim/basis_record.h) the naive path may keep while it runs;
  /// 0: none. 16 MB holds about 4,000 s at 0.125 s.
  std::size_t max_basis_record_bytes = 16u << 20;
};

/// The requests a campaign runs, in index order, each with its CampaignRun parameters filled.
struct PlannedRun {
  RunRequest request;
  CampaignRun run;
};
std::vector<PlannedRun> PlanSweep(const RunRequest& base, const FaultTimeSweep& sweep);
std::vector<PlannedRun> PlanParameterStudy(const RunRequest& base, const ParameterStudy& study);
std::vector<PlannedRun> PlanNoiseStudy(const RunRequest& base, const NoiseStudy& study);

/// Runs every planned run and summarizes. A run stops at its detection unless its scenario
/// enables recovery: then it flies to the end, switching its controller as RunExperiment does,
/// and keeps its recovery section. Throws std::invalid_argument if the plan is empty, exceeds
/// kMaxCampaignRuns, a request is bad, or recovery is asked for together with a calibration (the
/// calibrated methods judge the real vehicle without the switch). A fault-time sweep
/// (experiment/sweep_shape.h) without recovery takes the branching fast path
/// (experiment/branching_sweep.h), whose records equal the naive path's; any other plan runs
/// naively.
CampaignResult RunCampaign(std::vector<PlannedRun> plan, const CampaignOptions& options = {});

/// The whole result of a campaign run in shares (CampaignOptions::only_runs) from the runs of
/// every share: the runs sorted by index and summarized as RunCampaign summarizes the whole plan
/// (errors left out of the summary, cancelled when fewer than `planned_runs` runs arrived), the
/// recovery sections summarized when there are any.
/// Calibrated verdicts are kept per run but not summarized (residual_summaries stays empty).
/// Throws std::invalid_argument if a run index repeats or is not below planned_runs.
CampaignResult MergeCampaignShares(std::vector<CampaignRun> runs, std::size_t planned_runs);

/// The naive path -- every run simulates its own real vehicle from t = 0 to its detection, and
/// its basis vehicle too unless the runs sharing the first run's basis are enough to pay for a
/// recorded one (sim/basis_record.h) -- kept callable for the benchmark and the equivalence
/// test. Same contract as RunCampaign.
CampaignResult RunCampaignNaive(std::vector<PlannedRun> plan, const CampaignOptions& options = {});

}  // namespace subfdc::experiment
