#pragma once
// docs/reproduction.md from the results of `subfdc reproduce`: the paper's numbers beside ours and
// the account of every difference, each number in the prose taken from these results.

#include <optional>
#include <string>
#include <vector>

#include "experiment/campaign.h"
#include "experiment/run_experiment.h"

namespace subfdc::cli {

/// One full run of the paper's experiment examined at its first detection: how far the real
/// vehicle had moved from the basis vehicle, against what the basis block and the integrator
/// could resolve there.
struct DetectionProbe {
  experiment::RunRequest request;
  experiment::RunResult run;  ///< Samples and every block kept.
  /// Real minus basis at the detection sample (m, rad); zero without a detection.
  double depth_difference_m = 0.0;
  double pitch_difference_rad = 0.0;
  /// Sample standard deviation of the basis depth and pitch over the deciding block (m, rad).
  double block_depth_sd_m = 0.0;
  double block_pitch_sd_rad = 0.0;
  /// Correlation of basis depth and pitch over the deciding block: the eigenvalues of the
  /// autoscaled block's covariance are 1 +- it, so 1 - |it| measures how nearly singular it is.
  double block_correlation = 0.0;
  /// Largest |real depth - real depth with tolerances 1e-4 times tighter| up to the detection
  /// (m): the integrator's own error there. Negative when not measured.
  double integrator_depth_error_m = -1.0;
};

/// A measurement resolution for the detector: depth in ft, the three angles in deg.
struct ResolutionSetting {
  double depth_ft = 0.0;
  double angle_deg = 0.0;
};

/// The noise-free sweeps at one resolution, and the 250 s stern plane jam with it.
struct ResolutionSweeps {
  ResolutionSetting resolution;
  experiment::CampaignResult b1, b2;
  DetectionProbe stern250;
};

/// The noise study at one detector setting.
struct NoiseStudyCase {
  int n_var = 2;
  int n_obsv = 17;
  double alpha = 0.05;
  ResolutionSetting resolution;
  experiment::CampaignResult result;
};

/// B.1 and B.2 with one of our modelling choices changed.
struct SensitivityCase {
  std::string choice;  ///< What changed, e.g. "vehicle length 40 m".
  experiment::CampaignResult b1, b2;
};

/// One cell of the Fig. 4 study over a fault-time sweep instead of one fault time.
struct AveragedStudyCell {
  int n_var = 2;
  int n_obsv_minus_n_var = 15;
  double alpha = 0.05;
  experiment::CampaignResult sweep;
};

/// Eq. (7)'s promise tested where the basis itself is noisy: the detector on two independent
/// noisy no-fault runs (one as basis, the other as new data), every exceedance a false alarm.
struct NoisyBasisFalseAlarms {
  int n_var = 2;
  double alpha = 0.05;
  int pairs = 0;
  std::vector<std::string> groups;
  std::vector<long> decided;   ///< Blocks with the group's statistic defined, per group.
  std::vector<long> exceeded;  ///< Of those, blocks over the threshold, per group.
};

struct ReproductionResults {
  experiment::RunRequest base;
  std::string figures_prefix;  ///< Path of the figures folder relative to the report, with '/'.
  double sweep_step_s = 0.25;
  double resolution_step_s = 1.0;
  int noise_seeds = 20;
  experiment::CampaignResult b1, b2, study, rudder_study;
  /// The paper's noise study, n_var = 2 then 1.
  std::vector<NoiseStudyCase> noise;
  /// Noise-free jams at 250 s (the figures) and the stern plane jam at 600 s (the steady tail).
  DetectionProbe stern250, rudder250, stern600;
  /// The first noisy no-fault run (n_var = 2), examined at its false alarm.
  DetectionProbe noise_false_alarm;
  /// Figs. 6 and 7: the jams at 250 s under the paper's noise with n_var = 1 (seed 1).
  DetectionProbe noisy_stern250, noisy_rudder250;
  /// The 600 s stern plane jam with a resolution of 0.01 ft and 0.01 deg.
  DetectionProbe stern600_resolved;
  std::vector<ResolutionSweeps> resolution_sweeps;  ///< The first is resolution 0.
  std::vector<NoiseStudyCase> resolution_noise;
  int resolution_noise_seeds = 10;
  std::vector<SensitivityCase> sensitivity;
  /// Parallel analysis (Section 2.C) instead of n_var = 2 on B.1 and B.2, and a no-fault run
  /// with it (the components it keeps per block).
  experiment::CampaignResult parallel_b1, parallel_b2;
  DetectionProbe parallel_no_fault;
  double averaged_step_s = 5.0;
  std::vector<AveragedStudyCell> averaged_study;
  /// The paper's noise study over block lengths and alphas.
  std::vector<NoiseStudyCase> noise_grid;
  int noisy_basis_pairs = 10;
  std::vector<NoisyBasisFalseAlarms> noisy_basis;
};

/// The whole report (Markdown).
std::string ReproductionReport(const ReproductionResults& results);

}  // namespace subfdc::cli
