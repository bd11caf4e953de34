#include "experiment/branching_sweep.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "detect/basis_block_model.h"
#include "experiment/parallel_runs.h"
#include "experiment/sweep_shape.h"
#include "sim/twin_simulation.h"
#include "sim/vehicle_loop.h"

namespace subfdc::experiment {

namespace {

constexpr int kColumns = sim::kMeasuredVariableCount;

/// The no-fault run, kept whole: what every faulted run shares up to its fault.
struct NoFaultTrajectory {
  std::vector<double> t_s;
  std::vector<sim::Measurement> reference;
  Eigen::MatrixXd basis;  ///< n_samples x 8, the basis vehicle's measurements.
  Eigen::MatrixXd real;   ///< The no-fault real vehicle's (sensor model and mismatch included).
  std::vector<sim::VehicleLoopState> real_state;  ///< Real loop before each sample's Step.
};

NoFaultTrajectory SimulateNoFault(const sim::TwinSimulation& twin) {
  const sim::Scenario& scenario = twin.scenario();
  const std::size_t n = scenario.SampleCount();
  NoFaultTrajectory out;
  out.t_s.resize(n);
  out.reference.resize(n);
  out.basis.resize(static_cast<Eigen::Index>(n), kColumns);
  out.real_state.resize(n);
  // With noise or a mismatched model, the no-fault real vehicle is a loop of its own.
  const bool noisy = !scenario.noise.empty() || scenario.model_mismatch.active();
  sim::VehicleLoop basis(twin.vehicle(), twin.autopilot(), scenario, {}, {});
  std::optional<sim::VehicleLoop> real;
  if (noisy) {
    real.emplace(twin.real_vehicle(), twin.autopilot(), scenario, std::vector<sim::Fault>{},
                 scenario.noise);
    out.real.resize(static_cast<Eigen::Index>(n), kColumns);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    out.t_s[k] = static_cast<double>(k) * scenario.sample_time_s;  // As TwinSimulation::Step.
    out.reference[k] = scenario.maneuver.At(out.t_s[k]);
    sim::VehicleLoop& real_loop = noisy ? *real : basis;
    out.real_state[k] = real_loop.Snapshot();
    out.basis.row(row) = basis.Step(out.t_s[k], out.reference[k]).measured.transpose();
    if (noisy) out.real.row(row) = real->Step(out.t_s[k], out.reference[k]).measured.transpose();
  }
  if (!noisy) out.real = out.basis;
  return out;
}

/// The last sample at or before t_s: samples up to it are those of the no-fault run.
std::size_t LastSampleAtOrBefore(const std::vector<double>& t_s, double time_s) {
  const double dt = t_s.size() > 1 ? t_s[1] : 1.0;
  auto k = static_cast<std::size_t>(std::max(0.0, std::floor(time_s / dt)));
  k = std::min(k, t_s.size() - 1);
  while (k + 1 < t_s.size() && t_s[k + 1] <= time_s) ++k;
  while (k > 0 && t_s[k] > time_s) --k;
  return k;
}

struct FirstDecision {
  std::optional<double> t_s;
  std::string fault_class;
  std::vector<std::optional<double>> margins;
};

/// Everything the runs share, read-only once built.
struct Shared {
  const sim::TwinSimulation* twin = nullptr;
  NoFaultTrajectory trajectory;
  detect::BasisModelEvaluator evaluator;
  std::vector<detect::BasisBlockModel> blocks;
  long first_block_start = 0;
  int n_obsv = 0;
  /// First block at which the no-fault run decides a fault (blocks.size() if none), and its class.
  std::size_t no_fault_detection_block = 0;
  std::string no_fault_detection_class;
  std::vector<std::optional<double>> no_fault_detection_margins;

  long BlockEnd(std::size_t b) const {
    return first_block_start + static_cast<long>(b + 1) * n_obsv - 1;
  }
};

/// Per thread: one loop, one block, one workspace, sized once.
struct Workspace {
  explicit Workspace(const Shared& shared)
      : loop(shared.twin->real_vehicle(), shared.twin->autopilot(), shared.twin->scenario(), {},
             shared.twin->scenario().noise),
        block(shared.n_obsv, kColumns),
        detector(shared.evaluator.MakeWorkspace()) {}
  sim::VehicleLoop loop;
  Eigen::MatrixXd block;
  detect::BlockWorkspace detector;
  detect::Decision decision;
};

/// One faulted run from its fault sample to its first decision (or the end).
FirstDecision RunOne(const Shared& shared, const std::vector<sim::Fault>& faults, Workspace& w) {
  const NoFaultTrajectory& tr = shared.trajectory;
  const std::size_t n_samples = tr.t_s.size();
  const std::size_t k_fault = LastSampleAtOrBefore(tr.t_s, faults.front().time_s);
  const long first_new = static_cast<long>(k_fault) + 1;  // First sample that may differ.
  std::size_t b = 0;
  if (first_new > shared.first_block_start) {
    b = static_cast<std::size_t>((first_new - shared.first_block_start) / shared.n_obsv);
  }
  if (shared.no_fault_detection_block < b) {
    return {tr.t_s[static_cast<std::size_t>(shared.BlockEnd(shared.no_fault_detection_block))],
            shared.no_fault_detection_class, shared.no_fault_detection_margins};
  }
  w.loop.Restore(tr.real_state[k_fault], tr.t_s[k_fault], faults);
  for (std::size_t k = k_fault; k < n_samples; ++k) {
    const auto measured = w.loop.Step(tr.t_s[k], tr.reference[k]).measured;
    if (b >= shared.blocks.size()) continue;  // Past the last full block: only the end matters.
    const long block_start = shared.BlockEnd(b) - shared.n_obsv + 1;
    const long last = static_cast<long>(k);
    if (last < block_start) continue;
    if (last == static_cast<long>(k_fault) || last == block_start) {
      // Rows of this block before the fault's sample are the no-fault run's.
      for (long j = block_start; j < first_new && j <= last; ++j) {
        w.block.row(j - block_start) = tr.real.row(j);
      }
    }
    if (last >= first_new) w.block.row(last - block_start) = measured.transpose();
    if (last < shared.BlockEnd(b)) continue;
    shared.evaluator.Evaluate(shared.blocks[b], w.block, w.detector, w.decision);
    if (w.decision.kind == detect::DecisionKind::kFault) {
      return {tr.t_s[k], w.decision.fault_class, DecidingMargins(w.detector.results)};
    }
    ++b;
  }
  return {};
}

Shared Prepare(const sim::TwinSimulation& twin, const DetectorSettings& settings) {
  const detect::DetectorConfig config = settings.ToDetectorConfig();
  Shared shared{&twin,
                SimulateNoFault(twin),
                detect::BasisModelEvaluator(config, kColumns),
                {},
                config.first_block_start,
                config.n_obsv,
                0,
                {},
                {}};
  const auto n_samples = static_cast<long>(shared.trajectory.t_s.size());
  const long usable = n_samples - shared.first_block_start;
  const std::size_t n_blocks = usable > 0 ? static_cast<std::size_t>(usable / config.n_obsv) : 0;
  Workspace w(shared);
  shared.no_fault_detection_block = n_blocks;
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const long start = shared.BlockEnd(b) - config.n_obsv + 1;
    shared.blocks.push_back(
        shared.evaluator.Prepare(shared.trajectory.basis.middleRows(start, config.n_obsv)));
    if (shared.no_fault_detection_block < n_blocks) continue;
    shared.evaluator.Evaluate(shared.blocks[b],
                              shared.trajectory.real.middleRows(start, config.n_obsv), w.detector,
                              w.decision);
    if (w.decision.kind == detect::DecisionKind::kFault) {
      shared.no_fault_detection_block = b;
      shared.no_fault_detection_class = w.decision.fault_class;
      shared.no_fault_detection_margins = DecidingMargins(w.detector.results);
    }
  }
  return shared;
}

}  // namespace

CampaignResult RunBranchingSweep(const std::vector<PlannedRun>& plan,
                                 const CampaignOptions& options) {
  if (!IsFaultTimeSweep(plan)) {
    throw std::invalid_argument(
        "RunBranchingSweep: the plan is not a fault-time sweep (two or more runs, one fault each, "
        "differing only in the fault time)");
  }
  for (const auto& p : plan) p.request.Validate();
  RunRequest base = plan.front().request;
  base.scenario.faults.clear();
  const sim::TwinSimulation twin(base.scenario);  // Plant and autopilot, as every naive run's.
  std::optional<Shared> prepared;
  try {
    prepared.emplace(Prepare(twin, base.detector));
  } catch (const std::exception&) {
    return RunCampaignNaive(plan, options);
  }
  const Shared& shared = *prepared;
  const double duration_s = base.scenario.maneuver.duration_s;
  const double last_t_s = shared.trajectory.t_s.back();

  return RunInParallel(plan, options, [&]() -> CampaignWorker {
    auto w = std::make_shared<Workspace>(shared);  // one per worker thread
    return [&, w](const PlannedRun& planned, CampaignRun& run) {
      const sim::Fault& fault = planned.request.scenario.faults.front();
      FirstDecision d = RunOne(shared, planned.request.scenario.faults, *w);
      run.record = detect::MakeRunRecord(fault.time_s, std::string(sim::FaultKindName(fault.kind)),
                                         d.t_s, d.fault_class, d.t_s ? duration_s : last_t_s);
      run.deciding_margins = std::move(d.margins);
      return true;
    };
  });
}

}  // namespace subfdc::experiment
