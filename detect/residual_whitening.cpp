#include "detect/residual_whitening.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::detect {

namespace {

/// Sample covariance from n values with sum s and sum of outer products ss, plus the floor.
Eigen::MatrixXd Covariance(double n, const Eigen::VectorXd& s, const Eigen::VectorXd& s2,
                           const Eigen::MatrixXd& ss) {
  Eigen::MatrixXd c = (ss - s * s2.transpose() / n) / (n - 1.0);
  return c;
}

/// Inverse of the lower Cholesky factor of `cov` (with the variance floor on its diagonal).
Eigen::MatrixXd InverseCholeskyFactor(Eigen::MatrixXd cov, const char* what, int segment) {
  const auto m = cov.rows();
  cov = 0.5 * (cov + cov.transpose()).eval();
  cov.diagonal().array() += ResidualWhitening::kVarianceFloor;
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(std::string("ResidualWhitening: the ") + what +
                                " covariance of segment " + std::to_string(segment) +
                                " is not positive definite");
  }
  Eigen::MatrixXd inverse = Eigen::MatrixXd::Identity(m, m);
  llt.matrixL().solveInPlace(inverse);
  return inverse;
}

}  // namespace

ResidualMomentAccumulator::ResidualMomentAccumulator(int channels, int samples, int segment_samples)
    : channels_(channels), samples_(samples), segment_samples_(segment_samples) {
  if (channels < 1 || samples < 1 || segment_samples < 1) {
    throw std::invalid_argument(
        "ResidualMomentAccumulator: channels = " + std::to_string(channels) +
        ", samples = " + std::to_string(samples) +
        ", segment_samples = " + std::to_string(segment_samples) + ": each must be >= 1");
  }
  const int count = (samples + segment_samples - 1) / segment_samples;
  Segment zero;
  zero.sum = zero.sum_x = zero.sum_y = Eigen::VectorXd::Zero(channels);
  zero.sum_outer = zero.sum_xx = zero.sum_yy = zero.sum_yx =
      Eigen::MatrixXd::Zero(channels, channels);
  segments_.assign(static_cast<std::size_t>(count), zero);
}

void ResidualMomentAccumulator::AddRun(const Eigen::MatrixXd& residual) {
  if (residual.rows() != samples_ || residual.cols() != channels_) {
    throw std::invalid_argument("ResidualMomentAccumulator::AddRun: residual is " +
                                std::to_string(residual.rows()) + " x " +
                                std::to_string(residual.cols()) + ", expected " +
                                std::to_string(samples_) + " x " + std::to_string(channels_));
  }
  if (!residual.allFinite()) {
    throw std::invalid_argument(
        "ResidualMomentAccumulator::AddRun: residual has a non-finite value");
  }
  for (int k = 0; k < samples_; ++k) {
    Segment& s = segments_[static_cast<std::size_t>(k / segment_samples_)];
    const auto y = residual.row(k).transpose();
    s.n += 1.0;
    s.sum += y;
    s.sum_outer.selfadjointView<Eigen::Lower>().rankUpdate(y);
    if (k == 0) continue;
    const auto x = residual.row(k - 1).transpose();
    s.n_pairs += 1.0;
    s.sum_x += x;
    s.sum_y += y;
    s.sum_xx.selfadjointView<Eigen::Lower>().rankUpdate(x);
    s.sum_yy.selfadjointView<Eigen::Lower>().rankUpdate(y);
    s.sum_yx.noalias() += y * x.transpose();
  }
  ++runs_;
}

ResidualWhitening::ResidualWhitening(const ResidualMomentAccumulator& moments)
    : segment_samples_(moments.segment_samples()) {
  const int m = moments.channels();
  for (int j = 0; j < moments.segment_count(); ++j) {
    const auto& s = moments.segment(j);
    const double needed = m + 2;
    if (s.n < needed || s.n_pairs < needed) {
      throw std::invalid_argument("ResidualWhitening: segment " + std::to_string(j) + " has " +
                                  std::to_string(static_cast<long>(s.n)) + " samples and " +
                                  std::to_string(static_cast<long>(s.n_pairs)) +
                                  " lag pairs; at least " + std::to_string(m + 2) +
                                  " of each are needed (more calibration runs)");
    }
    const Eigen::MatrixXd sum_outer = s.sum_outer.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd sum_xx = s.sum_xx.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd sum_yy = s.sum_yy.selfadjointView<Eigen::Lower>();
    Segment out;
    out.mean = s.sum / s.n;
    out.static_whitener =
        InverseCholeskyFactor(Covariance(s.n, s.sum, s.sum, sum_outer), "residual", j);
    // Regression of y = e_k on x = e_{k-1}: A = C_yx C_xx^-1, c = ybar - A xbar,
    // Q = C_yy - A C_xx A^T (the covariance of its errors).
    Eigen::MatrixXd c_xx = Covariance(s.n_pairs, s.sum_x, s.sum_x, sum_xx);
    c_xx.diagonal().array() += kVarianceFloor;
    const Eigen::MatrixXd c_yy = Covariance(s.n_pairs, s.sum_y, s.sum_y, sum_yy);
    const Eigen::MatrixXd c_yx = Covariance(s.n_pairs, s.sum_y, s.sum_x, s.sum_yx);
    const Eigen::LDLT<Eigen::MatrixXd> c_xx_ldlt(c_xx);
    out.transition = c_xx_ldlt.solve(c_yx.transpose()).transpose();
    out.intercept = s.sum_y / s.n_pairs - out.transition * (s.sum_x / s.n_pairs);
    const Eigen::MatrixXd q = c_yy - out.transition * c_yx.transpose();
    out.innovation_whitener = InverseCholeskyFactor(q, "innovation", j);
    segments_.push_back(std::move(out));
  }
}

ResidualWhitening::ResidualWhitening(int segment_samples, std::vector<Segment> segments)
    : segment_samples_(segment_samples), segments_(std::move(segments)) {
  if (segment_samples_ < 1 || segments_.empty()) {
    throw std::invalid_argument(
        "ResidualWhitening: segment_samples = " + std::to_string(segment_samples_) + " and " +
        std::to_string(segments_.size()) +
        " segments: need segment_samples >= 1 and one segment or more");
  }
  const auto m = segments_[0].mean.size();
  for (std::size_t j = 0; j < segments_.size(); ++j) {
    const auto& s = segments_[j];
    const bool ok = m >= 1 && s.mean.size() == m && s.intercept.size() == m &&
                    s.static_whitener.rows() == m && s.static_whitener.cols() == m &&
                    s.transition.rows() == m && s.transition.cols() == m &&
                    s.innovation_whitener.rows() == m && s.innovation_whitener.cols() == m;
    if (!ok) {
      throw std::invalid_argument("ResidualWhitening: segment " + std::to_string(j) +
                                  " does not have the sizes of segment 0 (" + std::to_string(m) +
                                  " channels)");
    }
  }
}

void ResidualWhitening::Whiten(WhiteningForm form, long k, const Eigen::VectorXd& e,
                               const Eigen::VectorXd* e_prev, Eigen::VectorXd& z) const {
  auto j = static_cast<std::size_t>(k / segment_samples_);
  if (j >= segments_.size()) j = segments_.size() - 1;
  const Segment& s = segments_[j];
  // The triangular product's operand, in a vector of this thread's that keeps its size from
  // call to call instead of a temporary per call: the whitening is shared by every run's monitor
  // (the allocator was about 5 % of a judged run: docs/performance.md). These are the steps
  // Eigen takes for the expression e - c - A e_prev in its temporary, so z is the same to the bit.
  thread_local Eigen::VectorXd operand;
  if (form == WhiteningForm::kInnovation && k >= 1 && e_prev != nullptr) {
    operand = e - s.intercept;
    operand.noalias() -= s.transition * *e_prev;
    z.noalias() = s.innovation_whitener.triangularView<Eigen::Lower>() * operand;
  } else {
    operand = e - s.mean;
    z.noalias() = s.static_whitener.triangularView<Eigen::Lower>() * operand;
  }
}

}  // namespace subfdc::detect
