#pragma once
// Detection beside the paper's: the twin residual e_k = y_real,k - y_basis,k on the monitored
// channels, whitened by a time-varying model of the no-fault residual estimated from calibration
// runs (detect/residual_whitening.h), a chart at every sample (detect/sequential_statistics.h)
// with a threshold for a target false-alarm probability per run fitted to the calibration runs'
// largest statistics (detect/tail_threshold.h), and the jam classified by fault signatures: the
// residual each hypothesis "surface s jammed at time t0 at angle a" predicts, simulated from the
// basis vehicle's state at t0, compared by likelihood (experiment/signature_classifier.h). What
// the no-fault residual looks like under noise: docs/design-notes.md#residuals-under-noise.
//
// The basis vehicle (nominal model, exact measurements, no fault) is the same for every seed, so
// it is simulated once per scenario (BasisTrajectory); every calibration or evaluation run
// simulates only the real vehicle. Calibration seeds are split in two disjoint sets: the
// whitening model is estimated on the first, the thresholds on the second, so a threshold is never
// fitted to the runs its whitening was estimated from.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "detect/residual_whitening.h"
#include "detect/run_effects.h"
#include "detect/sequential_statistics.h"
#include "detect/tail_threshold.h"
#include "sim/twin_simulation.h"
#include "sim/vehicle_loop.h"

namespace subfdc::experiment {

/// Limits on one calibration or evaluation, so a request cannot ask for unbounded work.
inline constexpr std::size_t kMaxCalibrationRuns = 100000;
inline constexpr std::size_t kMaxMethods = 12;

/// Where a residual comes from.
enum class ResidualSource {
  /// e_k = y_real,k - y_basis,k: the basis vehicle flies its own autopilot on exact measurements.
  kClosedLoopTwin,
  /// The one-step prediction error of the command-following twin
  /// (experiment/command_following_twin.h).
  kCommandFollowingTwin,
};
inline constexpr int kResidualSourceCount = 2;

/// "closed_loop_twin", "command_following_twin".
std::string_view ResidualSourceName(ResidualSource source);

/// One detection method: a name, the residual, its whitening form and the chart.
struct ResidualMethod {
  std::string name;
  ResidualSource source = ResidualSource::kClosedLoopTwin;
  detect::WhiteningForm whitening = detect::WhiteningForm::kInnovation;
  detect::ChartSettings chart;
  /// Subtract the run's own estimate of its run effects (detect/run_effects.h) before the
  /// whitening, which is then estimated from corrected calibration residuals. Innovation form
  /// only.
  bool remove_run_effects = false;
};

/// The methods compared by default, with the literature's usual settings (chosen before any
/// evaluation, never adjusted to one): MEWMA lambda = 0.1 (Lowry et al. 1992, Table 3's middle
/// row), MCUSUM k = 0.5 (Crosier 1988: half of a one-standard-deviation shift), and a 16-sample
/// (2 s) window T² (about the length of the paper's blocks), each on the innovation form of both
/// residuals; and the MEWMA on the static form of the closed-loop residual, to show what temporal
/// whitening buys. Then two that remove the run effects first (detect/run_effects.h): a MEWMA
/// with lambda = 0.01 on the closed-loop residual and one with lambda = 0.1 on the
/// command-following residual. Their charts were picked on a tuning evaluation of the realistic
/// preset (seeds 2000001-2000300, disjoint from the default calibration and evaluation seeds)
/// among MEWMA lambda 0.1, 0.03, 0.01, 0.003, MCUSUM k = 0.5 and windows of 16 and 80 samples:
/// the slow chart found the most jams, the fast one the stern plane and rudder jams soonest.
std::vector<ResidualMethod> DefaultResidualMethods();

/// How the jam is classified after an alarm (experiment/signature_classifier.h). The class is
/// named at the first sample from the alarm on where the best surface's log-likelihood exceeds
/// every other surface's by `decision_margin` (Wald's sequential test between the two leading
/// hypotheses: a wrong choice has probability about e^-margin when the model holds; Basseville &
/// Nikiforov 1993, Sec. 4.3), or at alarm + max_wait_s with the best surface then.
struct SignatureSettings {
  double search_s = 3.0;  ///< Jam times tried: from alarm - search_s to the alarm ...
  double step_s = 0.125;  ///< ... every step_s.
  double angle_step_rad = 0.25 * 3.14159265358979323846 / 180.0;  ///< Finite-difference step.
  double decision_margin = 9.21;                                  ///< ln(1e4).
  double max_wait_s = 30.0;
  /// Throws FieldError naming the field (path {"step_s"}, ...), its value and the rule.
  void Validate() const;
};

struct CalibrationSettings {
  std::vector<sim::MeasuredVariable> channels = {
      sim::MeasuredVariable::kDepth,     sim::MeasuredVariable::kPitch,
      sim::MeasuredVariable::kDepthRate, sim::MeasuredVariable::kPitchRate,
      sim::MeasuredVariable::kRoll,      sim::MeasuredVariable::kYaw,
      sim::MeasuredVariable::kRollRate,  sim::MeasuredVariable::kYawRate};
  int segment_samples = 8;  ///< Samples pooled per whitening segment (1 s at 0.125 s).
  /// Principal directions of the run effects (detect/run_effects.h), for methods that remove
  /// them: at most this many, and at most model_runs - 2.
  int run_effect_modes = 16;
  std::uint64_t first_seed = 1;
  int model_runs = 500;      ///< Seeds first_seed ... : the whitening model.
  int threshold_runs = 500;  ///< The next seeds: the thresholds.
  double false_alarm_per_run = 1e-4;
  std::vector<ResidualMethod> methods = DefaultResidualMethods();
  SignatureSettings signature;

  /// Throws FieldError naming the field, its value and the rule; the path is the field's in this
  /// struct ({"methods", 1, "chart", "lambda"}, {"signature", "step_s"}).
  void Validate() const;
  /// Whether a method removes the run effects of `source`.
  bool RemovesRunEffects(ResidualSource source) const;
  /// Runs of Calibrate's passes, its progress total: model runs (twice when a method removes run
  /// effects: once for the run-effect model, once for the whitening of the corrected residual,
  /// that time read from memory where the model pass kept them) and threshold runs.
  std::size_t PassRuns() const;
};

struct MethodCalibration {
  ResidualMethod method;
  std::vector<double> maxima;  ///< Largest statistic of each threshold run, in seed order.
  detect::GumbelFit fit;
  double threshold = 0.0;
};

/// A calibrated detector for one scenario: what a run request or an evaluation reuses.
struct Calibration {
  sim::Scenario scenario;  ///< The calibrated scenario, faults removed (noise_seed unused).
  CalibrationSettings settings;
  /// One whitening model per ResidualSource.
  std::array<detect::ResidualWhitening, kResidualSourceCount> whitening;
  /// Per ResidualSource that a method removing run effects uses: the run-effect model, fitted on
  /// the model runs, and the whitening of the corrected residual, estimated on the same runs.
  std::array<std::optional<detect::RunEffectModel>, kResidualSourceCount> run_effects;
  std::array<detect::ResidualWhitening, kResidualSourceCount> corrected_whitening;
  std::vector<MethodCalibration> methods;
  /// Per surface (sim::Surface order), twice the standard deviation over the model runs of the
  /// real vehicle's commanded angle about the basis vehicle's: the jitter that the noise gives a
  /// healthy surface. A jam that stays within it of where the healthy autopilot would hold the
  /// surface cannot be told from healthy control (experiment/robust_evaluation.h).
  sim::SurfaceAngles noise_equivalent_angle_rad{};
};

/// The basis vehicle's run, kept whole: measurements, surface angles and loop states.
struct BasisTrajectory {
  std::vector<double> t_s;
  std::vector<sim::Measurement> reference;
  std::vector<sim::Measurement> measured;
  std::vector<sim::SurfaceAngles> commanded_rad;
  std::vector<sim::VehicleLoopState> state;  ///< Before each sample's Step.
};

/// Simulates the basis vehicle of `twin`'s scenario once.
BasisTrajectory SimulateBasis(const sim::TwinSimulation& twin);

/// The real vehicle of one run: its measurements and commands from sample `first` on, with the
/// loop states before each sample (for branching a faulted run from a no-fault one).
struct RealTrajectory {
  std::size_t first = 0;
  std::vector<sim::Measurement> measured;
  std::vector<sim::SurfaceAngles> commanded_rad;
  std::vector<sim::VehicleLoopState> state;
};

/// Both residuals of a run, sample by sample: rows k - first of each matrix hold e_k on the
/// monitored channels, indexed by ResidualSource.
struct RunResiduals {
  std::array<Eigen::MatrixXd, kResidualSourceCount> rows;
};

/// The residuals of a whole real trajectory (first = 0) against the basis, the command-following
/// twin flying `vehicle` (the nominal model).
RunResiduals ComputeResiduals(const sim::ConstantSpeedVehicle& vehicle,
                              const sim::Scenario& scenario, const BasisTrajectory& basis,
                              const RealTrajectory& real,
                              const std::vector<sim::MeasuredVariable>& channels);

/// Per ResidualSource whose run effects a calibration removes, the posterior its monitors'
/// corrections share (detect/run_effects.h); null for the other sources.
using RunEffectPosteriors =
    std::array<std::shared_ptr<const detect::RunEffectPosterior>, kResidualSourceCount>;
/// The posteriors of `calibration.run_effects`, for the monitors of many runs.
RunEffectPosteriors MakeRunEffectPosteriors(const Calibration& calibration);

struct CalibrationOptions {
  int threads = 2;
  /// Called after each calibration run with (finished, total), serialized.
  std::function<void(std::size_t, std::size_t)> on_progress;
  const std::atomic<bool>* cancel = nullptr;
  /// The model pass keeps the residuals of the sources whose run effects are removed, for as
  /// many of its runs as fit in this many bytes (the first runs of a share, and in all the
  /// shares one CalibrationPasses runs together; 1 MiB a run for the paper's 1000 s and both
  /// sources), and the corrected pass reads them instead of simulating those runs again; they
  /// are released as it reads them. 0 simulates every run twice. A run is the same bits either
  /// way: it depends only on its seed.
  std::size_t max_kept_residual_bytes = std::size_t{1} << 30;
};

/// Calibrate's Monte Carlo passes, in the order they run: the model seeds (the whitening, the
/// noise-equivalent angles and the run-effect models), the model seeds again with their run
/// effects removed (only when a method removes them: the corrected whitening), and the threshold
/// seeds (each method's threshold).
enum class CalibrationPass { kModel, kCorrectedModel, kThreshold };

/// What one calibration run gives its pass's fit.
struct CalibrationRunData {
  /// kModel: each source's residual (samples x channels); kCorrectedModel: the corrected
  /// residual of each source whose run effects a method removes (the others empty).
  std::array<Eigen::MatrixXd, kResidualSourceCount> residual;
  /// kModel: per surface, the sum over the run's samples of (real command - basis command)^2,
  /// and the number of samples.
  std::array<double, sim::kSurfaceCount> jitter_sum_sq{};
  double jitter_samples = 0.0;
  /// kThreshold: each method's largest statistic over the run.
  std::vector<double> maxima;
};

/// Calibrate in pieces, for running a pass's seeds in shares (subfdc-mpi spreads them over
/// processes). A run depends only on its seed and on what the earlier passes fitted, and a pass's
/// fit takes the runs of the pass one by one in index order -- the sums it accumulates are then
/// those of one process on any thread count -- so shares run anywhere and added in order give
/// Calibrate's calibration bit for bit. Calibrate itself is: for each pass, RunShare of every
/// run, Add in order, Finish.
class CalibrationPasses {
 public:
  /// Validates (std::invalid_argument) and simulates the basis vehicle once.
  CalibrationPasses(const sim::Scenario& scenario, const CalibrationSettings& settings);

  /// The passes to run, in order.
  std::vector<CalibrationPass> Passes() const;
  /// The runs of a pass (0 for kCorrectedModel when no method removes run effects).
  std::size_t Runs(CalibrationPass pass) const;
  /// The runs of the passes before it: with Runs, the progress over every pass.
  std::size_t RunsBefore(CalibrationPass pass) const;

  /// The calibration so far: scenario, settings and methods (no thresholds yet), and what the
  /// finished passes fitted. A pass's runs use the fits of the passes before it.
  const Calibration& calibration() const { return calibration_; }
  /// Takes what another fit of the same scenario and settings has fitted so far (its whitening,
  /// run-effect models, noise-equivalent angles and methods): for a process that runs shares of
  /// the next pass without adding the runs of this one itself.
  void Adopt(const Calibration& fitted);

  /// Simulates the runs `runs` (ascending indices below Runs(pass)) on options.threads threads
  /// and hands each run's data to on_run(index, data) in index order, serialized;
  /// options.on_progress(done, runs.size()) after each run. Throws as Calibrate does; an
  /// exception of on_run is thrown as the failure of the run it was handed (std::runtime_error
  /// "item t: ...", t its place in `runs`), and no run is handed on after it. The model
  /// pass keeps residuals for the corrected pass within options.max_kept_residual_bytes, and
  /// the corrected pass reads the kept runs of its share instead of simulating them.
  void RunShare(CalibrationPass pass, const std::vector<std::size_t>& runs,
                const CalibrationOptions& options,
                const std::function<void(std::size_t, const CalibrationRunData&)>& on_run);
  /// Model runs whose residuals are kept for the corrected pass and not yet read by it.
  std::size_t KeptRuns() const;
  /// Adds run `index` of `pass` to the pass's fit. Throws std::invalid_argument unless the runs
  /// of a pass come in index order, each once, or when the data's sizes are not the pass's.
  void Add(CalibrationPass pass, std::size_t index, const CalibrationRunData& data);
  /// Fits the pass from its runs, the residual sources on up to `threads` threads (each source's
  /// fit is its own, so the fit does not depend on the thread count). Throws
  /// std::invalid_argument unless every run was added.
  void Finish(CalibrationPass pass, int threads = 1);

 private:
  Calibration calibration_;
  std::unique_ptr<sim::TwinSimulation> twin_;
  BasisTrajectory basis_;
  std::array<bool, kResidualSourceCount> corrects_{};
  std::array<std::size_t, 3> added_{};  ///< Per pass: runs added so far.
  std::vector<detect::ResidualMomentAccumulator> moments_, corrected_moments_;
  std::array<std::vector<Eigen::MatrixXd>, kResidualSourceCount> segment_means_;
  /// Per model run: the residual of each source whose run effects are removed, when kept.
  std::vector<std::array<Eigen::MatrixXd, kResidualSourceCount>> kept_residuals_;
  RunEffectPosteriors posteriors_;  ///< Of calibration_.run_effects, once they are fitted.
  std::array<double, sim::kSurfaceCount> jitter_sum_sq_{};
  double jitter_count_ = 0.0;
  std::vector<std::vector<double>> maxima_;  ///< Per method, per threshold run.
};

/// Runs the calibration runs of `scenario` (its faults removed) and estimates the whitening, the
/// thresholds and the noise-equivalent angles. Throws std::invalid_argument for bad settings or
/// scenario, std::runtime_error when cancelled; a run that fails to simulate fails the
/// calibration (its error names the seed).
Calibration Calibrate(const sim::Scenario& scenario, const CalibrationSettings& settings,
                      const CalibrationOptions& options = {});

/// Every calibrated method's chart over both residuals, sample by sample.
class ResidualMonitor {
 public:
  /// Factors the run-effect posteriors for this monitor alone.
  explicit ResidualMonitor(const Calibration& calibration);
  /// Shares `posteriors`, which must be MakeRunEffectPosteriors(calibration) (a source with run
  /// effects and no posterior: std::invalid_argument).
  ResidualMonitor(const Calibration& calibration, const RunEffectPosteriors& posteriors);

  /// Back to sample 0 (before any residual).
  void Reset();
  /// Adds e_k of each source for the next sample k; returns each method's statistic at k in
  /// `statistics`.
  void Push(const std::array<Eigen::VectorXd, kResidualSourceCount>& e,
            std::vector<double>& statistics);
  long samples() const { return samples_; }

 private:
  const Calibration& calibration_;
  std::vector<detect::SequentialChart> charts_;
  std::array<Eigen::VectorXd, kResidualSourceCount> previous_;
  std::array<Eigen::VectorXd, kResidualSourceCount> z_static_, z_innovation_;
  std::array<std::optional<detect::RunEffectCorrection>, kResidualSourceCount> correction_;
  std::array<Eigen::VectorXd, kResidualSourceCount> corrected_, previous_corrected_, z_corrected_;
  long samples_ = 0;
};

}  // namespace subfdc::experiment
