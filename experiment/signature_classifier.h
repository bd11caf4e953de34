#pragma once
// Classification of a jam by its signature. After an alarm at sample k_a, each hypothesis
// H(s, k0) "surface s has held angle a since sample k0" says what the real vehicle's surfaces
// did: its own commands (which its controller knows), except s, frozen at a. Replaying the
// command-following twin (experiment/command_following_twin.h) from its state at k0 with those
// surface angles gives the innovations nu_k(a) that H predicts: noise and model error alone when
// H is right, the jam's signature left over when it is wrong. Linearized in the angle about the
// command a0 of surface s at k0 (the angle a surface jammed "at its current value" holds):
//   nu_k(a) = nu_k(a0) + (a - a0) g_k,   g_k = (nu_k(a0 + h) - nu_k(a0)) / h,
// so the whitened innovation (the calibration's innovation form of that residual) is
// z_k(a) = u_k - (a - a0) v_k, and the Gaussian log-likelihood over the window [k_lo, k] shared by
// every hypothesis of one alarm (k_lo the earliest jam time tried),
//   l(s, k0) = max_a -1/2 sum ||z_k(a)||^2 = -1/2 (sum ||u||^2 - (sum u.v)^2 / sum ||v||^2),
// is a generalized likelihood ratio test with the jam time and angle as nuisance parameters
// (Willsky & Jones, "A generalized likelihood ratio approach to the detection and estimation of
// jumps in linear systems", IEEE Trans. Automatic Control 21(1), 1976; Basseville & Nikiforov,
// "Detection of Abrupt Changes", 1993, Sec. 7.2). The window grows sample by sample after the
// alarm until one surface leads every other by the decision margin (SignatureSettings); that
// surface is the class, and the estimated jam time and angle come with it. The angle is estimated
// because under noise it differs from run to run: docs/design-notes.md#jam-size-under-noise.

#include <memory>
#include <optional>
#include <vector>

#include "experiment/command_following_twin.h"
#include "experiment/residual_detection.h"
#include "sim/faults.h"

namespace subfdc::experiment {

/// The best hypothesis of one surface.
struct ClassLikelihood {
  sim::FaultKind kind = sim::FaultKind::kSternPlaneJam;
  double log_likelihood = 0.0;
  double jam_time_s = 0.0;
  double jam_angle_rad = 0.0;
};

struct SignatureDiagnosis {
  sim::FaultKind kind = sim::FaultKind::kSternPlaneJam;  ///< The winner.
  double decision_time_s = 0.0;  ///< When the class was named (SignatureSettings).
  bool by_margin = false;        ///< Named by the margin (false: at the end of the wait).
  double jam_time_s = 0.0;
  double jam_angle_rad = 0.0;
  double log_likelihood = 0.0;
  double no_fault_log_likelihood = 0.0;  ///< Same window, no jam.
  std::vector<ClassLikelihood> classes;  ///< One per surface, in kDiagnosedJams order.
};

/// The jams it tells apart.
inline constexpr sim::FaultKind kDiagnosedJams[] = {
    sim::FaultKind::kSternPlaneJam, sim::FaultKind::kRudderJam, sim::FaultKind::kBowPlaneJam};

/// What one run recorded for its diagnosis, sample by sample from k = 0.
struct RunRecording {
  std::vector<sim::Measurement> measured;
  std::vector<sim::SurfaceAngles> commanded_rad;
  std::vector<CommandFollowingTwin::State> twin_state;  ///< Before each sample's Step.
  Eigen::MatrixXd innovation;  ///< The twin's innovations on the monitored channels, row k.
  std::size_t samples = 0;     ///< Rows recorded so far.
};

class SignatureClassifier {
 public:
  /// `twin` (the nominal vehicle) and `calibration` must outlive the classifier.
  SignatureClassifier(const sim::TwinSimulation& twin, const std::vector<double>& t_s,
                      const Calibration& calibration);

  /// Diagnoses one alarm per entry of `alarms` (the sample of each method's alarm; nullopt: no
  /// alarm, no diagnosis), whichever residual raised it. Equal alarms share one diagnosis. The
  /// decision waits for data at most until the end of `run`'s recording.
  std::vector<std::optional<SignatureDiagnosis>> Diagnose(
      const RunRecording& run, const std::vector<std::optional<std::size_t>>& alarms);

  /// Samples of data a decision may need after its alarm (SignatureSettings::max_wait_s).
  std::size_t WaitSamples() const;

 private:
  SignatureDiagnosis DiagnoseOne(const RunRecording& run, std::size_t alarm);

  /// A twin restored to `state`, from a pool reused across diagnoses (each twin owns an
  /// integrator, which is costly to create).
  CommandFollowingTwin& PooledTwin(std::size_t index, const CommandFollowingTwin::State& state);

  const sim::TwinSimulation& twin_;
  const std::vector<double>& t_s_;
  const Calibration& calibration_;
  std::vector<std::unique_ptr<CommandFollowingTwin>> pool_;
};

}  // namespace subfdc::experiment
