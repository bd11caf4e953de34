#pragma once
// One run of the paper's experiment (Fig. 1 applied to Section 3): simulate the basis and the real
// vehicle on the same references, feed their measured variables block by block to the T^2
// detector, and judge the first decision against the injected fault.

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include "detect/block_detector.h"
#include "detect/campaign_statistics.h"
#include "experiment/basis_cache.h"
#include "experiment/detector_settings.h"
#include "experiment/recovery_outcome.h"
#include "sim/twin_simulation.h"

namespace subfdc::experiment {

struct RunRequest {
  sim::Scenario scenario;
  DetectorSettings detector;

  /// Scenario rules, then detector rules: FieldError with the path under {"scenario"} or
  /// {"detector"}.
  void Validate() const;
  bool operator==(const RunRequest&) const = default;
};

/// The paper's scenario and detector, no fault.
RunRequest PaperRunRequest();
/// The "realistic" preset's scenario (sim::RealisticScenario) with the paper's detector.
RunRequest RealisticRunRequest();

/// What to keep and whom to tell while a run goes on. Callbacks run on the simulating thread.
struct RunOptions {
  bool keep_samples = true;
  /// Stop simulating once the detector has decided (campaigns need only the record).
  bool stop_at_detection = false;
  std::function<void(const sim::Sample&)> on_sample;
  std::function<void(const detect::BlockResult&)> on_block;
  /// Checked every sample; when it becomes true the run stops and is marked cancelled.
  const std::atomic<bool>* cancel = nullptr;
  /// Where the basis run comes from when not null (experiment/basis_cache.h): the samples are the
  /// same bits either way, but a scenario the cache has seen simulates only the real vehicle.
  BasisCache* basis_cache = nullptr;
};

struct RunResult {
  std::vector<sim::Sample> samples;  ///< Empty unless keep_samples.
  std::vector<detect::BlockResult> blocks;
  std::optional<detect::Detection> detection;
  detect::RunRecord record;
  std::size_t samples_simulated = 0;
  bool cancelled = false;
  /// With scenario.recovery.enabled: the switch and the motion after the jam.
  std::optional<RecoveryOutcome> recovery;
};

/// The earliest fault of the scenario, if any: its time and its class name.
std::optional<sim::Fault> FirstFault(const sim::Scenario& scenario);

/// Runs the request. With scenario.recovery.enabled, the paper's detector's first classification
/// at t_d schedules the real vehicle's switch to the controller for that class at t_d +
/// recovery.delay_s (a class that names no jam kind switches nothing), and the run's recovery
/// section follows it; stop_at_detection is then ignored, since the recovery comes after. Throws
/// std::invalid_argument for a bad request; simulation failures (OdeIntegrationError,
/// std::domain_error) propagate.
RunResult RunExperiment(const RunRequest& request, const RunOptions& options = {});

}  // namespace subfdc::experiment
