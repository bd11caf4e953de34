#pragma once
// Run effects: the part of a no-fault twin residual that persists through one run and changes
// from run to run. A model mismatch drawn per run (each hydrodynamic derivative off by a few per
// cent) or a sensor bias drawn per run makes the residual of that run follow one trajectory
// shape for its whole length; the whitening of detect/residual_whitening.h pools every run, so
// it can only widen its covariance by that spread, and a chart with a long memory sees the
// persistent shape as a shift. Such an effect is a random effect (one draw per run) in the
// language of mixed models; estimating it from the run's own data so far and subtracting the
// estimate is the adaptive (parameter-estimating) residual of robust fault detection (Chen &
// Patton, "Robust Model-Based Fault Diagnosis for Dynamic Systems", 1999, Sec. 2.4 and Ch. 3,
// where the unknown model errors are a disturbance with a known direction).
//
// Model, per segment j of S samples and m channels: the segment mean ebar_j of a run's residual,
// standardized per component as y_j = (ebar_j - mu_j) / s_j (mu_j, s_j the mean and standard
// deviation over the calibration runs; elementwise), is
//   y_j = Phi_j c + w_j,   c ~ N(0, diag(lambda)),   w_j ~ N(0, diag(d_j)),
// where Phi_j (m x r) holds rows j*m .. j*m + m-1 of the r leading principal directions V (J*m x r)
// of the standardized segment means over the calibration runs (the paper's PCA, applied across
// runs instead of across the samples of one block), lambda_i their variances (the eigenvalues
// of the sample covariance) and d the variance the r directions leave per component.
//
// Online, causal: after segment j is complete, the posterior of c (Gaussian, information form)
//   H_j = diag(1/lambda) + sum_{i<=j} Phi_i^T diag(1/d_i) Phi_i,
//   b_j = sum_{i<=j} Phi_i^T diag(1/d_i) y_i,    c_hat_j = H_j^-1 b_j,
// and a sample k of segment j' is corrected by the estimate from the segments before j':
//   e'_k = e_k - s_j' .* (Phi_j' c_hat_{j'-1}),    c_hat_{-1} = 0.
// The corrected residual still has to be whitened (by a whitening estimated from corrected
// calibration residuals) and its chart thresholded by Monte Carlo: the Gaussian model sets the
// weights of the estimate, never the false-alarm rate. A fault's signature that lies along V is
// partly absorbed by the estimate as the run goes on; the prior keeps that slow.

#include <Eigen/Dense>
#include <memory>
#include <vector>

namespace subfdc::detect {

/// The fitted model of the run effects of one residual. Sizes: J segments, m channels, r modes.
struct RunEffectModel {
  int segment_samples = 1;     ///< S.
  int channels = 0;            ///< m.
  Eigen::MatrixXd mean;        ///< mu, J x m.
  Eigen::MatrixXd scale;       ///< s, J x m (floored at 1e-8 in the channel's SI unit).
  Eigen::MatrixXd directions;  ///< V, J*m x r, unit columns; row j*m + c is segment j, channel c.
  Eigen::VectorXd variances;   ///< lambda, r, descending, > 0.
  Eigen::VectorXd leftover;    ///< d, J*m, > 0: variance the r directions leave.

  int segments() const { return static_cast<int>(mean.rows()); }
  int modes() const { return static_cast<int>(variances.size()); }

  /// Throws FieldError (path {}: the model as a whole) when the sizes disagree or a variance is
  /// not > 0.
  void Validate() const;
};

/// Segment means of one run's residual: row j is the mean of rows j*S .. j*S + S-1 of
/// `residual` (samples x m; the last segment may be shorter). Size ceil(samples / S) x m.
Eigen::MatrixXd SegmentMeans(const Eigen::MatrixXd& residual, int segment_samples);

/// Fits the model from the segment means of N calibration runs (each J x m, as SegmentMeans
/// gives) by the leading eigenpairs of the N x N Gram matrix of the standardized, centred means
/// (the same directions as an SVD of the N x J*m data): the Gram matrix at N^2 J m / 2, its
/// min(modes, N - 2, J m) largest eigenpairs by restarted Lanczos (Spectra). Keeps those whose
/// eigenvalue is > 1e-12 times the largest. Throws std::invalid_argument when N < 3, modes < 1,
/// the runs' sizes differ, they do not vary, or the eigenpairs fail to converge.
RunEffectModel FitRunEffects(const std::vector<Eigen::MatrixXd>& segment_means, int segment_samples,
                             int modes);

/// What the correction of every run of one model shares. The information matrices H_j above
/// depend on the model alone, not on a run's data, so their Cholesky factors are computed once
/// here rather than at every segment of every run. Sizes: J factors of r x r. Immutable: one
/// posterior may serve many threads.
class RunEffectPosterior {
 public:
  /// Copies the model; throws FieldError as RunEffectModel::Validate does.
  explicit RunEffectPosterior(const RunEffectModel& model);
  const RunEffectModel& model() const { return model_; }
  /// The Cholesky factorization of H_j, 0 <= j < J.
  const Eigen::LLT<Eigen::MatrixXd>& Information(int j) const {
    return information_[static_cast<std::size_t>(j)];
  }
  /// The bytes it holds: its copy of the model (mu, s, V, lambda, d) and the J factors of r x r.
  std::size_t MemoryBytes() const;

 private:
  RunEffectModel model_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> information_;
};

/// The online correction of one run, sample by sample from k = 0.
class RunEffectCorrection {
 public:
  /// Factors the model's information matrices for this correction alone (a RunEffectPosterior
  /// of its own).
  explicit RunEffectCorrection(const RunEffectModel& model);
  /// Shares `posterior` (not null: std::invalid_argument) with other corrections of its model.
  explicit RunEffectCorrection(std::shared_ptr<const RunEffectPosterior> posterior);

  /// Back to no sample seen (c_hat = 0).
  void Reset();
  /// e'_k for the next sample k, given e_k (size m); folds e_k into the estimate once its
  /// segment is complete. Samples past the model's last segment are corrected with the last
  /// segment's directions and no longer update the estimate.
  void Correct(const Eigen::VectorXd& e, Eigen::VectorXd& corrected);

  const Eigen::VectorXd& estimate() const { return estimate_; }  ///< c_hat, size r.

 private:
  void CloseSegment();

  const RunEffectModel& model() const { return posterior_->model(); }

  std::shared_ptr<const RunEffectPosterior> posterior_;
  Eigen::VectorXd weighted_;   ///< b.
  Eigen::VectorXd estimate_;   ///< c_hat.
  Eigen::VectorXd projected_;  ///< Phi_j c_hat, Correct's workspace.
  Eigen::VectorXd segment_sum_;
  int segment_count_ = 0;  ///< Samples of the open segment so far.
  long samples_ = 0;
};

}  // namespace subfdc::detect
