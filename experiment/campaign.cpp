#include "experiment/campaign.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "experiment/basis_cache.h"
#include "experiment/branching_sweep.h"
#include "experiment/campaign_verdicts.h"
#include "experiment/parallel_runs.h"
#include "experiment/sweep_shape.h"

namespace subfdc::experiment {

namespace {

sim::Fault JamAt(sim::FaultKind kind, double time_s) {
  return {kind, time_s, std::nullopt};
}

CampaignRun Describe(const RunRequest& request) {
  CampaignRun run;
  if (const auto fault = FirstFault(request.scenario)) {
    run.fault_kind = fault->kind;
    run.fault_time_s = fault->time_s;
  }
  if (const auto* fixed = std::get_if<detect::FixedComponents>(&request.detector.components)) {
    run.n_var = fixed->n_var;
  }
  run.n_obsv = request.detector.n_obsv;
  run.alpha = request.detector.alpha;
  if (request.scenario.DependsOnNoiseSeed()) run.noise_seed = request.scenario.noise_seed;
  return run;
}

void Append(std::vector<PlannedRun>& plan, RunRequest request) {
  if (plan.size() >= kMaxCampaignRuns) {
    throw std::invalid_argument("campaign has more than " + std::to_string(kMaxCampaignRuns) +
                                " runs");
  }
  CampaignRun run = Describe(request);
  run.index = plan.size();
  plan.push_back({std::move(request), std::move(run)});
}

void RequireFinite(const char* field, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(field) + " = " + std::to_string(value) +
                                ": must be a finite number");
  }
}

}  // namespace

std::vector<double> FaultTimeSweep::FaultTimes() const {
  RequireFinite("sweep.first_fault_s", first_fault_s);
  RequireFinite("sweep.last_fault_s", last_fault_s);
  RequireFinite("sweep.step_s", step_s);
  if (!(step_s > 0.0)) {
    throw std::invalid_argument("sweep.step_s = " + std::to_string(step_s) + ": must be positive");
  }
  if (last_fault_s < first_fault_s) {
    throw std::invalid_argument("sweep.last_fault_s = " + std::to_string(last_fault_s) +
                                ": must not be before first_fault_s");
  }
  const double count = std::floor((last_fault_s - first_fault_s) / step_s + 1e-9) + 1.0;
  if (count > static_cast<double>(kMaxCampaignRuns)) {
    throw std::invalid_argument("sweep has " + std::to_string(count) + " fault times: at most " +
                                std::to_string(kMaxCampaignRuns));
  }
  std::vector<double> times;
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    times.push_back(first_fault_s + static_cast<double>(i) * step_s);  // no accumulated round-off
  }
  return times;
}

std::vector<PlannedRun> PlanSweep(const RunRequest& base, const FaultTimeSweep& sweep) {
  std::vector<PlannedRun> plan;
  for (const double t : sweep.FaultTimes()) {
    RunRequest request = base;
    request.scenario.faults = {JamAt(sweep.kind, t)};
    Append(plan, std::move(request));
  }
  return plan;
}

std::vector<PlannedRun> PlanParameterStudy(const RunRequest& base, const ParameterStudy& study) {
  std::vector<PlannedRun> plan;
  for (const int n_var : study.n_var) {
    for (const int extra : study.n_obsv_minus_n_var) {
      for (const double alpha : study.alpha) {
        RunRequest request = base;
        request.scenario.faults = {JamAt(study.kind, study.fault_time_s)};
        request.detector.components = detect::FixedComponents{n_var};
        request.detector.n_obsv = n_var + extra;
        request.detector.alpha = alpha;
        Append(plan, std::move(request));
      }
    }
  }
  return plan;
}

std::vector<PlannedRun> PlanNoiseStudy(const RunRequest& base, const NoiseStudy& study) {
  if (study.seeds < 1) {
    throw std::invalid_argument("noise_study.seeds = " + std::to_string(study.seeds) +
                                ": must be at least 1");
  }
  if (!base.scenario.DependsOnNoiseSeed()) {
    throw std::invalid_argument(
        "noise_study: the base scenario has no measurement noise and no model mismatch drawn "
        "from the noise seed");
  }
  std::vector<PlannedRun> plan;
  for (int i = 0; i < study.seeds; ++i) {
    for (const auto& kind : study.cases) {
      RunRequest request = base;
      request.scenario.noise_seed = study.first_seed + static_cast<std::uint64_t>(i);
      request.scenario.faults.clear();
      if (kind) request.scenario.faults = {JamAt(*kind, study.fault_time_s)};
      Append(plan, std::move(request));
    }
  }
  return plan;
}

CampaignResult RunCampaign(std::vector<PlannedRun> plan, const CampaignOptions& options) {
  // Fault-time sweeps branch from one no-fault trajectory, up to their detections only.
  return !PlanHasRecovery(plan) && plan.size() <= kMaxCampaignRuns && IsFaultTimeSweep(plan)
             ? RunBranchingSweep(plan, options)
             : RunCampaignNaive(std::move(plan), options);
}

CampaignResult MergeCampaignShares(std::vector<CampaignRun> runs, std::size_t planned_runs) {
  std::sort(runs.begin(), runs.end(),
            [](const CampaignRun& a, const CampaignRun& b) { return a.index < b.index; });
  CampaignResult result;
  result.planned_runs = planned_runs;
  std::vector<detect::RunRecord> records;
  std::vector<RecoveredRun> recovered;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].index >= planned_runs || (i > 0 && runs[i].index == runs[i - 1].index)) {
      throw std::invalid_argument("campaign run index " + std::to_string(runs[i].index) +
                                  ": repeated or not below the plan's " +
                                  std::to_string(planned_runs) + " runs");
    }
    if (!runs[i].error.empty()) continue;
    records.push_back(runs[i].record);
    if (runs[i].recovery) recovered.push_back({&*runs[i].recovery, runs[i].record.expected_class});
  }
  result.summary = detect::Summarize(records);
  if (!recovered.empty()) result.recovery = SummarizeRecovery(recovered);
  result.runs = std::move(runs);
  result.cancelled = result.runs.size() < planned_runs;
  return result;
}

void SummarizeResidualVerdicts(const Calibration& calibration, const std::vector<PlannedRun>& plan,
                               CampaignResult& result) {
  result.residual_methods.clear();
  for (const auto& m : calibration.methods) result.residual_methods.push_back(m.method.name);
  std::vector<sim::FaultKind> kinds;
  std::vector<EvaluationRun> runs;
  for (const CampaignRun& run : result.runs) {
    if (!run.error.empty()) continue;
    if (run.index >= plan.size()) {
      throw std::invalid_argument("campaign run index " + std::to_string(run.index) +
                                  ": not in the plan's " + std::to_string(plan.size()) + " runs");
    }
    EvaluationRun e;
    e.seed = plan[run.index].request.scenario.noise_seed;
    e.kind = run.fault_kind;
    e.fault_time_s = run.fault_time_s;
    e.verdicts = run.residual_verdicts;
    if (e.kind && std::find(kinds.begin(), kinds.end(), *e.kind) == kinds.end()) {
      kinds.push_back(*e.kind);
    }
    runs.push_back(std::move(e));
  }
  std::sort(kinds.begin(), kinds.end());
  result.residual_summaries = SummarizeEvaluation(result.residual_methods, kinds, runs);
}

CampaignResult RunCampaignNaive(std::vector<PlannedRun> plan, const CampaignOptions& options) {
  if (plan.empty()) throw std::invalid_argument("campaign has no runs");
  if (plan.size() > kMaxCampaignRuns) {
    throw std::invalid_argument("campaign has " + std::to_string(plan.size()) + " runs: at most " +
                                std::to_string(kMaxCampaignRuns));
  }
  for (const auto& p : plan) p.request.Validate();

  // Studies and noise studies run one scenario's basis many times. A record of it costs one whole
  // basis run and saves each run the basis samples it would simulate, at least up to its first
  // fault (a run stops at its detection): it is made when the runs sharing the first run's basis
  // would simulate more than that before their faults. Their samples are the same bits either way.
  const sim::Scenario first_basis = sim::BasisScenario(plan.front().request.scenario);
  const double duration_s = first_basis.maneuver.duration_s;
  const auto shares_first = [&first_basis](const PlannedRun& p) {
    return sim::BasisScenario(p.request.scenario) == first_basis;
  };
  double basis_s_saved = 0.0;
  const auto count = [&](const PlannedRun& p) {
    if (!shares_first(p)) return;
    const auto fault = FirstFault(p.request.scenario);
    basis_s_saved += fault ? std::clamp(fault->time_s, 0.0, duration_s) : duration_s;
  };
  if (options.only_runs) {
    for (const std::size_t i : *options.only_runs) {
      if (i < plan.size()) count(plan[i]);
    }
  } else {
    for (const auto& p : plan) count(p);
  }
  std::optional<BasisCache> basis_cache;
  if (basis_s_saved > duration_s &&
      sim::BasisRecordBytes(first_basis) <= options.max_basis_record_bytes) {
    basis_cache.emplace(4 * sim::BasisRecordBytes(first_basis));
    // Recorded once, before the threads start; without a record (its basis fails, or memory
    // does) every run simulates its own and meets any failure itself, as its error.
    try {
      if (!basis_cache->Find(first_basis)) basis_cache.reset();
    } catch (const std::exception&) {
      basis_cache.reset();
    }
  }

  CampaignResult result = RunInParallel(plan, options, [&]() -> CampaignWorker {
    RunOptions run_options;
    run_options.keep_samples = false;
    run_options.stop_at_detection = true;
    run_options.cancel = options.cancel;
    return [run_options, &basis_cache, shares_first](const PlannedRun& planned,
                                                     CampaignRun& run) mutable {
      run_options.basis_cache = basis_cache && shares_first(planned) ? &*basis_cache : nullptr;
      const RunResult r = RunExperiment(planned.request, run_options);
      if (r.cancelled) return false;
      run.record = r.record;
      run.recovery = r.recovery;
      if (r.detection) {
        for (const auto& block : r.blocks) {
          if (block.t_end_s == r.detection->t_s)
            run.deciding_margins = DecidingMargins(block.groups);
        }
      }
      return true;
    };
  });
  result.basis_recorded = basis_cache.has_value();
  return result;
}

}  // namespace subfdc::experiment
