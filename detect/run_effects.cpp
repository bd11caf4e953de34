#include "detect/run_effects.h"

#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "validation/field_error.h"

namespace subfdc::detect {

namespace {

constexpr double kScaleFloor = 1e-8;

/// The `count` largest eigenvalues of a symmetric matrix (descending) and their unit
/// eigenvectors (columns).
struct LeadingEigenpairs {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
};

/// Restarted Lanczos (Spectra's SymEigsSolver) on the lower triangle of `symmetric` (n x n),
/// 0 < count < n: a few eigenpairs at about count n^2 + n ncv^2 per restart (ncv = min(n,
/// 2 count + 1)) instead of a whole decomposition's ~9 n^3. Spectra starts from a fixed
/// pseudo-random vector, so the result is the same bits on every call. Converged when each of
/// the count Ritz pairs' residual estimates is below 1e-12 times max(|its Ritz value|,
/// eps^(2/3)). Where the matrix's rank is below count, the Ritz values past it are rounding
/// noise, which the caller's cut drops. Their threshold is then absolute (about 4e-23), so their
/// convergence is observed, not guaranteed: they converged in the test of such runs
/// (tests/detect/test_robust_statistics.cpp,
/// RunEffects.RunsOfNearlyLowerRankThanTheModesAskedForKeepTheirRankAsNumpy). Throws
/// std::invalid_argument when Spectra throws or does not converge.
LeadingEigenpairs LeadingEigenpairsOf(const Eigen::MatrixXd& symmetric, Eigen::Index count) {
  const Eigen::Index n = symmetric.rows();
  constexpr Eigen::Index kMaxRestarts = 1000;  // Spectra's default.
  Spectra::DenseSymMatProd<double, Eigen::Lower> product(symmetric);
  Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double, Eigen::Lower>> solver(
      product, count, std::min(n, 2 * count + 1));
  const auto failed = [n](const std::string& why) {
    return std::invalid_argument("FitRunEffects: the eigen decomposition of the " +
                                 std::to_string(n) + " x " + std::to_string(n) + " Gram matrix " +
                                 why);
  };
  try {
    solver.init();
    solver.compute(Spectra::SortRule::LargestAlge, kMaxRestarts, 1e-12,
                   Spectra::SortRule::LargestAlge);
  } catch (const std::bad_alloc&) {
    throw;  // Memory exhaustion is not the fit's bad input.
  } catch (const std::exception& e) {
    // What Spectra throws: std::invalid_argument, std::logic_error, std::runtime_error.
    throw failed(std::string("failed: ") + e.what());
  }
  if (solver.info() != Spectra::CompInfo::Successful) throw failed("did not converge");
  return {solver.eigenvalues(), solver.eigenvectors()};
}

}  // namespace

void RunEffectModel::Validate() const {
  const auto j = mean.rows();
  const auto m = static_cast<Eigen::Index>(channels);
  const auto r = variances.size();
  if (segment_samples < 1 || channels < 1 || j < 1 || mean.cols() != m || scale.rows() != j ||
      scale.cols() != m || directions.rows() != j * m || directions.cols() != r || r < 1 ||
      leftover.size() != j * m) {
    throw FieldError({}, "RunEffectModel: sizes disagree (segments " + std::to_string(j) +
                             ", channels " + std::to_string(channels) + ", modes " +
                             std::to_string(r) + ")");
  }
  if (!(variances.array() > 0.0).all() || !(leftover.array() > 0.0).all() ||
      !(scale.array() > 0.0).all() || !directions.allFinite() || !mean.allFinite()) {
    throw FieldError({},
                     "RunEffectModel: every variance and scale must be > 0 and every value finite");
  }
}

Eigen::MatrixXd SegmentMeans(const Eigen::MatrixXd& residual, int segment_samples) {
  if (segment_samples < 1) {
    throw std::invalid_argument(
        "SegmentMeans: segment_samples = " + std::to_string(segment_samples) + ": must be >= 1");
  }
  const auto n = residual.rows();
  const Eigen::Index s = segment_samples;
  const Eigen::Index segments = (n + s - 1) / s;
  Eigen::MatrixXd out(segments, residual.cols());
  for (Eigen::Index j = 0; j < segments; ++j) {
    const Eigen::Index first = j * s;
    const Eigen::Index count = std::min(s, n - first);
    out.row(j) = residual.middleRows(first, count).colwise().mean();
  }
  return out;
}

RunEffectModel FitRunEffects(const std::vector<Eigen::MatrixXd>& segment_means, int segment_samples,
                             int modes) {
  const auto runs = static_cast<Eigen::Index>(segment_means.size());
  if (runs < 3 || modes < 1) {
    throw std::invalid_argument("FitRunEffects: " + std::to_string(runs) + " runs and " +
                                std::to_string(modes) + " modes: needs >= 3 runs, >= 1 mode");
  }
  const Eigen::Index j = segment_means[0].rows();
  const Eigen::Index m = segment_means[0].cols();
  for (const auto& run : segment_means) {
    if (run.rows() != j || run.cols() != m) {
      throw std::invalid_argument("FitRunEffects: runs of different sizes");
    }
  }
  const Eigen::Index dims = j * m;
  // Data matrix, one run per row, row-major flattening of each run's J x m means.
  Eigen::MatrixXd x(runs, dims);
  for (Eigen::Index n = 0; n < runs; ++n) {
    const auto& run = segment_means[static_cast<std::size_t>(n)];
    for (Eigen::Index seg = 0; seg < j; ++seg) x.row(n).segment(seg * m, m) = run.row(seg);
  }
  RunEffectModel out;
  out.segment_samples = segment_samples;
  out.channels = static_cast<int>(m);
  const Eigen::RowVectorXd mean = x.colwise().mean();
  x.rowwise() -= mean;
  Eigen::RowVectorXd scale =
      (x.colwise().squaredNorm() / static_cast<double>(runs - 1)).cwiseSqrt();
  scale = scale.cwiseMax(kScaleFloor);
  x.array().rowwise() /= scale.array();
  out.mean = Eigen::Map<const Eigen::MatrixXd>(mean.data(), m, j).transpose();
  out.scale = Eigen::Map<const Eigen::MatrixXd>(scale.data(), m, j).transpose();

  // Only the lower triangle: the eigen solver reads the Gram matrix as self-adjoint.
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(runs, runs);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(x);
  // Identical runs leave x zero, and Lanczos has nothing to build a basis from.
  if (!(gram.diagonal().array() > 0.0).any()) {
    throw std::invalid_argument("FitRunEffects: the runs do not vary");
  }
  // J m bounds the centred data's rank, as N - 1 does; the fit has always kept at most N - 2.
  const Eigen::Index wanted = std::min<Eigen::Index>({modes, runs - 2, dims});
  const LeadingEigenpairs eigen = LeadingEigenpairsOf(gram, wanted);
  const Eigen::VectorXd& values = eigen.values;  // Descending.
  // At least one kept: a nonzero positive semi-definite matrix's largest eigenvalue is > 0, and
  // so is Lanczos's largest Ritz value (its Krylov space starts at A v0).
  const double largest = values(0);
  int keep = 0;
  while (keep < wanted && values(keep) > 1e-12 * largest) ++keep;
  out.directions.resize(dims, keep);
  out.variances.resize(keep);
  for (int i = 0; i < keep; ++i) {
    const double value = values(i);
    out.directions.col(i) = x.transpose() * eigen.vectors.col(i) / std::sqrt(value);
    out.variances(i) = value / static_cast<double>(runs - 1);
  }
  // Standardized, every component has variance 1; the kept directions explain sum_i lambda_i
  // v_i(d)^2 of it.
  const Eigen::VectorXd explained = out.directions.array().square().matrix() * out.variances;
  out.leftover = (Eigen::VectorXd::Ones(dims) - explained).cwiseMax(1e-6);
  out.Validate();
  return out;
}

std::size_t RunEffectPosterior::MemoryBytes() const {
  const auto bytes_of = [](const auto& m) {
    return static_cast<std::size_t>(m.size()) * sizeof(double);
  };
  std::size_t bytes = sizeof(*this) + bytes_of(model_.mean) + bytes_of(model_.scale) +
                      bytes_of(model_.directions) + bytes_of(model_.variances) +
                      bytes_of(model_.leftover);
  for (const auto& factor : information_) bytes += sizeof(factor) + bytes_of(factor.matrixLLT());
  return bytes;
}

RunEffectPosterior::RunEffectPosterior(const RunEffectModel& model) : model_(model) {
  model_.Validate();
  const Eigen::Index m = model_.channels;
  // H_j accumulated as the correction once accumulated it at each segment's close, in the same
  // operations, so that a run's estimate is the same bits.
  Eigen::MatrixXd information = model_.variances.cwiseInverse().asDiagonal();
  information_.reserve(static_cast<std::size_t>(model_.segments()));
  for (Eigen::Index j = 0; j < model_.segments(); ++j) {
    const auto phi = model_.directions.middleRows(j * m, m);
    const Eigen::VectorXd inverse_d = model_.leftover.segment(j * m, m).cwiseInverse();
    information.noalias() += phi.transpose() * inverse_d.asDiagonal() * phi;
    information_.emplace_back(information);
  }
}

RunEffectCorrection::RunEffectCorrection(const RunEffectModel& model)
    : RunEffectCorrection(std::make_shared<const RunEffectPosterior>(model)) {}

RunEffectCorrection::RunEffectCorrection(std::shared_ptr<const RunEffectPosterior> posterior)
    : posterior_(std::move(posterior)) {
  if (!posterior_) throw std::invalid_argument("RunEffectCorrection: no posterior");
  Reset();
}

void RunEffectCorrection::Reset() {
  const int r = model().modes();
  weighted_ = Eigen::VectorXd::Zero(r);
  estimate_ = Eigen::VectorXd::Zero(r);
  segment_sum_ = Eigen::VectorXd::Zero(model().channels);
  segment_count_ = 0;
  samples_ = 0;
}

void RunEffectCorrection::CloseSegment() {
  const long j = (samples_ - 1) / model().segment_samples;
  if (j >= model().segments()) return;
  const Eigen::Index m = model().channels;
  const auto phi = model().directions.middleRows(j * m, m);
  const Eigen::VectorXd inverse_d = model().leftover.segment(j * m, m).cwiseInverse();
  const Eigen::VectorXd y = ((segment_sum_ / segment_count_).transpose() - model().mean.row(j))
                                .cwiseQuotient(model().scale.row(j))
                                .transpose();
  weighted_.noalias() += phi.transpose() * inverse_d.cwiseProduct(y);
  estimate_ = posterior_->Information(static_cast<int>(j)).solve(weighted_);
  segment_sum_.setZero();
  segment_count_ = 0;
}

void RunEffectCorrection::Correct(const Eigen::VectorXd& e, Eigen::VectorXd& corrected) {
  const Eigen::Index m = model().channels;
  const long j = std::min<long>(samples_ / model().segment_samples, model().segments() - 1);
  // The product goes to a member that keeps its size, not to a temporary per sample; the
  // operations are the same.
  projected_.noalias() = model().directions.middleRows(j * m, m) * estimate_;
  corrected = e - model().scale.row(j).transpose().cwiseProduct(projected_);
  segment_sum_ += e;
  ++segment_count_;
  ++samples_;
  if (samples_ % model().segment_samples == 0) CloseSegment();
}

}  // namespace subfdc::detect
