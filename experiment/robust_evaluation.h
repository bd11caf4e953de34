#pragma once
// Evaluation of calibrated detectors on fresh seeds: for each of M seeds one no-fault run, and
// for the first M_f of them one run per fault class with its fault time drawn uniformly in
// [first_fault_s, last_fault_s] from the seed; every residual method of the calibration and the
// paper's block detector judge the same runs. A faulted run shares its no-fault run's samples up to
// the fault (same seed, same noise) and is simulated from there. Seeds must be disjoint from the
// calibration's.
//
// A jam no sensor could see is reported apart, decided from the healthy run alone (never from a
// detector): over the window_s after the fault, the healthy autopilot's command of the jammed
// surface stays within the calibration's noise-equivalent angle of the jam angle.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "detect/campaign_statistics.h"
#include "experiment/detector_settings.h"
#include "experiment/residual_detection.h"
#include "experiment/signature_classifier.h"

namespace subfdc::experiment {

/// The false-alarm probabilities per run at which each residual method's operating curve is
/// drawn (thresholds from its calibrated tail fit), and the paper's alpha values for its curve.
inline constexpr double kCurveProbabilities[] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
inline constexpr double kCurveAlphas[] = {5e-2, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
inline constexpr std::size_t kCurvePoints = std::size(kCurveProbabilities);

struct EvaluationSettings {
  std::uint64_t first_seed = 1000001;
  int seeds = 100;  ///< No-fault runs, one per seed.
  /// The first fault_seeds seeds also get one run per kind; nullopt: every seed.
  std::optional<int> fault_seeds;
  int FaultSeeds() const { return fault_seeds.value_or(seeds); }
  std::vector<sim::FaultKind> kinds = {sim::FaultKind::kSternPlaneJam, sim::FaultKind::kRudderJam,
                                       sim::FaultKind::kBowPlaneJam};
  double first_fault_s = 50.0;
  double last_fault_s = 550.0;
  double undetectable_window_s = 60.0;
  /// The paper's block detector, judged beside the residual methods (name "paper").
  DetectorSettings paper = PaperDetectorSettings();

  /// Throws FieldError naming the field, its value and the rule; the path is the field's in this
  /// struct ({"kinds", 2}, {"paper", "n_obsv"}).
  void Validate() const;
};

/// One method's verdict on one run.
struct MethodVerdict {
  /// detection_time_s is when the class was named (residual methods: the diagnosis's decision,
  /// after the alarm); the paper's detector names it at its alarm.
  detect::RunRecord record;
  std::optional<double> alarm_time_s;           ///< Residual methods: the chart's first alarm.
  std::optional<SignatureDiagnosis> diagnosis;  ///< Residual methods, when they alarmed.
};

struct EvaluationRun {
  std::uint64_t seed = 0;
  std::optional<sim::FaultKind> kind;  ///< nullopt: the no-fault run.
  std::optional<double> fault_time_s;
  bool undetectable = false;
  double jam_angle_rad = 0.0;
  /// Largest |healthy command - jam angle| over the window after the fault.
  double healthy_departure_rad = 0.0;
  /// Per ResidualSource: the jam's signature-to-noise ratio over the same window,
  /// delta = sqrt(sum_k |z_k(faulted) - z_k(healthy)|^2), z the innovation-whitened residual of
  /// the calibration. The faulted run and the no-fault run of one seed share their noise and
  /// model error, so the difference is the jam's own effect on what the charts see: the
  /// noncentrality a test that knew the signature exactly would work with. 0 without a fault.
  std::array<double, kResidualSourceCount> signature_snr{};
  std::vector<MethodVerdict> verdicts;  ///< Calibration methods in order, then "paper".
  /// Per method (then "paper") and curve point: the first time the statistic exceeded that
  /// point's threshold (class not considered).
  std::vector<std::array<std::optional<double>, kCurvePoints>> curve_alarm_s;
};

/// Delays (detection - fault, s) of a set of runs.
struct DelaySummary {
  int count = 0;
  double median_s = 0.0, p95_s = 0.0, max_s = 0.0;
};

/// One point of a method's operating curve: false alarms per no-fault run against the delay of
/// the first alarm after the fault, over the detectable jams.
struct OperatingPoint {
  double nominal = 0.0;  ///< Target probability per run (residual methods) or alpha (paper).
  int false_alarms = 0, no_fault_runs = 0;
  double false_alarm_upper_bound = 0.0;
  int detected = 0, detectable = 0;  ///< Alarms at or after the fault.
  DelaySummary delay;
};

struct KindSummary {
  sim::FaultKind kind = sim::FaultKind::kSternPlaneJam;
  int runs = 0, detectable = 0;
  int correct = 0, misclassified = 0, missed = 0, premature = 0;  ///< Among the detectable.
  int undetectable_detected = 0;  ///< Undetectable runs the method still found (any class).
  DelaySummary correct_delay;     ///< Correct detectable runs.
};

struct MethodSummary {
  std::string name;
  int no_fault_runs = 0, false_alarms = 0;
  double false_alarm_upper_bound = 0.0;  ///< One-sided 95 % Clopper-Pearson, per run.
  std::vector<KindSummary> kinds;
  int detectable = 0, correct = 0;  ///< Over every kind.
  DelaySummary correct_delay;       ///< Over every kind.
  std::vector<OperatingPoint> curve;
};

/// How often the paper's blocks exceed their threshold in the no-fault runs: Eq. (7) promises
/// alpha per block and group for independent rows.
struct BlockExceedances {
  double alpha = 0.0;
  long blocks = 0;
  std::vector<std::string> groups;
  std::vector<long> exceeded;  ///< Per group.
};

struct Evaluation {
  EvaluationSettings settings;
  std::vector<std::string> method_names;  ///< Calibration methods, then "paper".
  std::vector<EvaluationRun> runs;        ///< Seed by seed: no-fault, then each kind.
  std::vector<MethodSummary> summaries;
  BlockExceedances paper_blocks;
};

struct EvaluationOptions {
  int threads = 2;
  std::function<void(std::size_t, std::size_t)> on_progress;  ///< (seeds done, seeds).
  const std::atomic<bool>* cancel = nullptr;
  /// When set, only these seed indices (ascending, below settings.seeds: seed first_seed + i)
  /// run: one process's share of an evaluation spread over several. The result holds only their
  /// runs, summaries and block counts, and on_progress counts against their number;
  /// MergeEvaluationShares makes the whole. A seed's runs do not depend on the other seeds, so
  /// a share's runs equal those of the same seeds in the whole evaluation.
  std::optional<std::vector<std::size_t>> only_seeds = std::nullopt;
};

/// Runs the evaluation. Throws std::invalid_argument for bad settings or seeds that overlap the
/// calibration's, Cancelled when cancelled; a run that fails to simulate fails the evaluation.
Evaluation Evaluate(const Calibration& calibration, const EvaluationSettings& settings,
                    const EvaluationOptions& options = {});

/// The whole evaluation from the results of its shares (EvaluationOptions::only_seeds) in seed
/// order: their runs concatenated, the paper's block counts summed, and the whole summarized as
/// Evaluate summarizes it; settings, method names and block groups from the first share. Throws
/// std::invalid_argument when there is no share, the shares' runs are not in ascending seed order,
/// or a share's block groups differ from the first's.
Evaluation MergeEvaluationShares(std::vector<Evaluation> shares);

/// Judges runs of one calibration by every method. What every run shares is built once, at
/// construction: the calibrated scenario's vehicles and no-fault basis (a simulation over the
/// scenario's duration), the curve thresholds and the run-effect posteriors (a factorization per
/// segment). A campaign judges all its runs with one, and Evaluate builds the same parts.
/// Immutable after construction, so one serves many threads; it keeps a reference to
/// `calibration`, which must outlive it. Throws FieldError as DetectorSettings::Validate does, and
/// std::invalid_argument as sim::TwinSimulation does for a scenario it cannot fly.
class CalibrationJudge {
 public:
  CalibrationJudge(const Calibration& calibration, const DetectorSettings& paper);
  /// A temporary calibration would not outlive the judge.
  CalibrationJudge(Calibration&&, const DetectorSettings&) = delete;
  ~CalibrationJudge();
  CalibrationJudge(const CalibrationJudge&) = delete;
  CalibrationJudge& operator=(const CalibrationJudge&) = delete;

  /// One run judged without branching: the real vehicle of the calibrated scenario with noise
  /// seed `seed` and `faults`, from t = 0. `statistics` (optional) receives each residual
  /// method's statistic at every sample (methods x samples). The verdicts are those Evaluate
  /// gives the same seed and faults (tests/experiment checks it).
  std::vector<MethodVerdict> JudgeRun(std::uint64_t seed, const std::vector<sim::Fault>& faults,
                                      std::vector<std::vector<double>>* statistics = nullptr) const;

  /// Every method's verdict on measurements a client brings instead of a simulated run: rows
  /// k = 0 .. n-1 of the real vehicle of the calibrated scenario at its sample times (t_k = k x
  /// the sample period), `measured` on all sim::MeasuredVariable (SI, as the sensors report them)
  /// and `commanded_rad` the autopilot's saturated commands; n <= the scenario's sample count.
  /// Nothing is known of faults, so each record is judged as a no-fault run (a detection is a
  /// "false_alarm"; the class and times are what counts). A record shorter than the scenario is
  /// judged on what it has: a diagnosis still waiting at its end names its best class then.
  /// Throws std::invalid_argument for sizes that differ or exceed the scenario's.
  std::vector<MethodVerdict> JudgeMeasurements(
      const std::vector<sim::Measurement>& measured,
      const std::vector<sim::SurfaceAngles>& commanded_rad) const;

  /// The bytes the judge holds beside the calibration: its recorded basis (each sample's time,
  /// reference, measurements, commands and loop state) and its run-effect posteriors (a copy of
  /// each run-effect model and its factors); the curve thresholds and the twin's vehicle, a few
  /// kilobytes, only by their structs' sizes.
  std::size_t MemoryBytes() const;

  /// The parts every run shares (defined in robust_evaluation.cpp). Public so that Evaluate,
  /// which builds its own, and the per-run parts there can name it.
  struct Shared;

 private:
  std::unique_ptr<const Shared> shared_;
};

/// The summaries of `runs` (exposed for tests).
std::vector<MethodSummary> SummarizeEvaluation(const std::vector<std::string>& method_names,
                                               const std::vector<sim::FaultKind>& kinds,
                                               const std::vector<EvaluationRun>& runs);

/// Delay statistics with the median as the mean of the middle pair and the 95th percentile as
/// numpy's default (linear interpolation between order statistics, "type 7").
DelaySummary SummarizeDelays(std::vector<double> delays_s);

}  // namespace subfdc::experiment
