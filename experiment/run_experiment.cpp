#include "experiment/run_experiment.h"

#include <algorithm>

#include "experiment/huge_pages.h"
#include "validation/field_error.h"

namespace subfdc::experiment {

void RunRequest::Validate() const {
  ValidateWithin({"scenario"}, [&] { scenario.Validate(); });
  ValidateWithin({"detector"}, [&] { detector.Validate(); });
}

RunRequest PaperRunRequest() {
  return {sim::PaperScenario(), PaperDetectorSettings()};
}

RunRequest RealisticRunRequest() {
  return {sim::RealisticScenario(), PaperDetectorSettings()};
}

std::optional<sim::Fault> FirstFault(const sim::Scenario& scenario) {
  if (scenario.faults.empty()) return std::nullopt;
  return *std::min_element(
      scenario.faults.begin(), scenario.faults.end(),
      [](const sim::Fault& a, const sim::Fault& b) { return a.time_s < b.time_s; });
}

RunResult RunExperiment(const RunRequest& request, const RunOptions& options) {
  request.Validate();
  sim::TwinSimulation simulation(request.scenario, options.basis_cache
                                                       ? options.basis_cache->Find(request.scenario)
                                                       : nullptr);
  detect::BlockDetector detector(request.detector.ToDetectorConfig(), sim::kMeasuredVariableCount);
  RunResult result;
  if (options.keep_samples) {
    result.samples.reserve(simulation.sample_count());
    AdviseHugePages(result.samples.data(), result.samples.capacity() * sizeof(sim::Sample));
  }
  double last_t_s = 0.0;
  const bool recovery = request.scenario.recovery.enabled;
  const auto first_fault = FirstFault(request.scenario);
  std::optional<RecoveryMonitor> monitor;
  if (recovery) monitor.emplace(first_fault ? first_fault->time_s : 0.0);
  while (!simulation.done()) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      result.cancelled = true;
      break;
    }
    const sim::Sample sample = simulation.Step();
    ++result.samples_simulated;
    last_t_s = sample.t_s;
    if (options.on_sample) options.on_sample(sample);
    const auto block = detector.Push(sample.basis.measured.transpose(),
                                     sample.real.measured.transpose(), sample.t_s);
    if (monitor) monitor->Add(sample, simulation.recovery_switch_t_s());
    if (options.keep_samples) result.samples.push_back(sample);
    if (block) {
      if (options.on_block) options.on_block(*block);
      result.blocks.push_back(*block);
      const auto& detection = detector.first_detection();
      if (recovery && detection) {
        if (const auto kind = sim::FaultKindFromName(detection->fault_class)) {
          simulation.ScheduleRecovery(*kind, detection->t_s + request.scenario.recovery.delay_s);
        }
      }
      if (options.stop_at_detection && !recovery && detection) break;
    }
  }
  if (monitor) result.recovery = monitor->Finish(simulation);
  result.detection = detector.first_detection();
  const auto& fault = first_fault;
  const double run_end_s = result.cancelled || (options.stop_at_detection && result.detection)
                               ? request.scenario.maneuver.duration_s
                               : last_t_s;
  result.record = detect::MakeRunRecord(
      fault ? std::optional<double>(fault->time_s) : std::nullopt,
      fault ? std::string(sim::FaultKindName(fault->kind)) : std::string(),
      result.detection ? std::optional<double>(result.detection->t_s) : std::nullopt,
      result.detection ? result.detection->fault_class : std::string(), run_end_s);
  return result;
}

}  // namespace subfdc::experiment
